#pragma once
// One field list per settings struct (CONVENTIONS habit 6). Each struct says, once, in
//   template <class V> static void fields(V& v);
// which fields it has: v(name, &S::member, FieldInfo{…}) for each, in file order. The job file
// reader (design/job.cpp), the run's settings JSON (writer and reader, fields_json.hpp) and the
// tests are visitors over it, so a new job key is one line in its struct's fields().
//
// A name may hold one dot ("opening.min"): the field sits in a mapping of that name, in the
// job file and in the settings JSON alike. A field whose member is itself a struct with
// fields() is a nested mapping.
#include <climits>
#include <span>
#include <string>
#include <utility>

namespace fingerforge {

struct FieldInfo {
  const char* unit = "";   // as the job file's errors name it ("mm", "rad", "weight", …)
  const char* doc = "";    // one line: what the value means
  // Whole numbers: the values the job file accepts ("expected <min> to <max>"); a value
  // outside is refused when the file is read.
  long long min = LLONG_MIN, max = LLONG_MAX;
  std::span<const char* const> choices = {};  // text: the values allowed ("expected 'a' or 'b'")
  const char* item = "value";  // a list of numbers: what one entry is ("spacing")
  // A nested struct whose keys sit in the parent's mapping in the job file but in a mapping
  // of its own name in the settings JSON (finger.tip_radius is finger.shape.tip_radius there).
  bool inline_in_file = false;
  bool null_is_default = false;  // a nested struct given as null in the job file keeps its defaults
};

// A text field's allowed values as its errors name them: "'a', 'b' or 'c'".
inline std::string expected_choices(std::span<const char* const> choices) {
  std::string expected;
  for (std::size_t i = 0; i < choices.size(); ++i) {
    if (i > 0) expected += i + 1 == choices.size() ? " or " : ", ";
    expected += std::string("'") + choices[i] + "'";
  }
  return expected;
}

namespace detail {
// "opening.min" → {"opening", "min"}; "depth" → {"", "depth"}.
inline std::pair<std::string, std::string> split_field_name(const char* name) {
  const std::string n = name;
  const auto dot = n.find('.');
  if (dot == std::string::npos) return {"", n};
  return {n.substr(0, dot), n.substr(dot + 1)};
}

struct FieldProbe {
  template <class S, class T>
  void operator()(const char*, T S::*, const FieldInfo& = {}) {}
};
}  // namespace detail

// True when T has a field list.
template <class T>
concept Described = requires(detail::FieldProbe& p) { T::fields(p); };

}  // namespace fingerforge
