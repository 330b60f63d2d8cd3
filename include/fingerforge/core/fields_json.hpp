#pragma once
// The settings JSON of a run (result.json "settings", the store's settings), written and read
// through each struct's field list (core/fields.hpp), so the writer (design) and the readers
// (report, sim) cannot drift apart. Header-only: only modules that already use nlohmann_json
// include it.
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include "fingerforge/core/error.hpp"
#include "fingerforge/core/fields.hpp"
#include "fingerforge/core/settings.hpp"

namespace fingerforge {

namespace detail {

template <class T>
struct IsOptional : std::false_type {};
template <class T>
struct IsOptional<std::optional<T>> : std::true_type {};

}  // namespace detail

// Every field of `s` as JSON: numbers, text, lists, null for an unset optional, a nested
// mapping for a nested struct (also one that sits inline in the job file).
template <Described S>
[[nodiscard]] nlohmann::json fields_to_json(const S& s) {
  nlohmann::json j = nlohmann::json::object();
  auto write = [&]<class T>(const char* name, T S::*m, const FieldInfo&) {
    const T& v = s.*m;
    nlohmann::json x;
    if constexpr (Described<T>) x = fields_to_json(v);
    else if constexpr (detail::IsOptional<T>::value) x = v ? nlohmann::json(*v) : nlohmann::json(nullptr);
    else if constexpr (std::is_same_v<T, ParamSpace>) {
      // One value as a number (a d_f-only job's settings as they always were), more as a list.
      if (v.values.empty()) x = nullptr;
      else if (v.single()) x = v.front();
      else x = v.values;
    }
    else x = v;
    const auto [group, key] = detail::split_field_name(name);
    if (group.empty()) j[key] = std::move(x);
    else j[group][key] = std::move(x);
  };
  S::fields(write);
  return j;
}

// Reads the fields of `s` from `j`. A key that is missing keeps the value `s` has (a run
// stored before the key existed reads as the default); a key of the wrong kind is an
// InputError naming `where` and the key.
template <Described S>
void fields_from_json(const nlohmann::json& j, S& s, const std::string& where) {
  using nlohmann::json;
  if (!j.is_object()) throw InputError(where + ": expected a mapping, found " + j.dump());
  auto read = [&]<class T>(const char* name, T S::*m, const FieldInfo&) {
    const auto [group, key] = detail::split_field_name(name);
    const json* p = &j;
    if (!group.empty()) {
      const auto g = j.find(group);
      if (g == j.end() || !g->is_object()) return;
      p = &*g;
    }
    const auto it = p->find(key);
    if (it == p->end()) return;
    const json& x = *it;
    const std::string f = where + "." + name;
    auto bad = [&](const char* expected) {
      throw InputError(f + ": expected " + std::string(expected) + ", found " + x.dump());
    };
    T& v = s.*m;
    if constexpr (Described<T>) {
      fields_from_json(x, v, f);
    } else if constexpr (detail::IsOptional<T>::value) {
      using U = typename T::value_type;
      if (x.is_null()) v.reset();
      else if constexpr (std::is_same_v<U, bool>) {
        if (!x.is_boolean()) bad("true, false or null");
        v = x.get<bool>();
      } else if (x.is_number()) v = x.get<U>();
      else bad("a number or null");
    } else if constexpr (std::is_same_v<T, bool>) {
      if (!x.is_boolean()) bad("true or false");
      v = x.get<bool>();
    } else if constexpr (std::is_integral_v<T>) {
      if (!x.is_number_integer()) bad("a whole number");
      if constexpr (std::is_unsigned_v<T>) {
        if (!x.is_number_unsigned()) bad("a whole number ≥ 0");
      }
      v = x.get<T>();
    } else if constexpr (std::is_floating_point_v<T>) {
      if (!x.is_number()) bad("a number");
      v = x.get<T>();
    } else if constexpr (std::is_same_v<T, std::string>) {
      if (!x.is_string()) bad("a text value");
      v = x.get<std::string>();
    } else if constexpr (std::is_same_v<T, ParamSpace>) {
      v.values.clear();
      if (x.is_null()) return;
      if (x.is_number()) {
        v.values = {x.get<double>()};
        return;
      }
      if (!x.is_array()) bad("a number, a list of numbers or null");
      for (const json& e : x) {
        if (!e.is_number()) bad("a number, a list of numbers or null");
        v.values.push_back(e.get<double>());
      }
    } else if constexpr (std::is_same_v<T, std::vector<double>>) {
      if (!x.is_array()) bad("a list of numbers");
      v.clear();
      for (const json& e : x) {
        if (!e.is_number()) bad("a list of numbers");
        v.push_back(e.get<double>());
      }
    } else {
      static_assert(sizeof(T) == 0, "fields_from_json: no reader for this field's type");
    }
  };
  S::fields(read);
}

}  // namespace fingerforge
