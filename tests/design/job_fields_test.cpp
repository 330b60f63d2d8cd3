// The settings' field lists (core/fields.hpp): every field they list is a job file key that
// the reader takes, the printed defaults name and parse back to, and the run's settings JSON
// writes and reads back unchanged.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>

#include "fingerforge/core/fields_json.hpp"
#include "fingerforge/design/job.hpp"
#include "fingerforge/design/run.hpp"
#include "support/job_error.hpp"

namespace fingerforge {
namespace {

template <class T>
struct IsOpt : std::false_type {};
template <class T>
struct IsOpt<std::optional<T>> : std::true_type {};

// Gives every field a value other than its default (and one that validate() accepts).
struct Perturb {
  template <Described S>
  static void apply(S& s) {
    auto f = [&]<class T>(const char*, T S::*m, const FieldInfo& info) {
      T& v = s.*m;
      if constexpr (Described<T>) apply(v);
      else if constexpr (std::is_same_v<T, std::optional<bool>>) v = true;
      else if constexpr (IsOpt<T>::value) v = 1.25;
      else if constexpr (std::is_same_v<T, std::string>) v = info.choices.empty() ? v + "x" : info.choices.back();
      else if constexpr (std::is_same_v<T, std::vector<double>>) v = {7, 11};
      else if constexpr (std::is_same_v<T, ParamSpace>) {
        // finger.tips_1's one other value is 2, which finger.d_1 (empty: as d_f) then measures.
        if (v.values.empty()) v = {7.0};
        else if (std::string(info.item) == "count") v = {2.0};
        else v = {v.front() + 0.5};
      } else if constexpr (std::is_same_v<T, std::uint64_t>) v = 7;
      else if constexpr (std::is_same_v<T, int>) v += 1;
      else v += 0.5;
    };
    S::fields(f);
  }
};

Job perturbed_job() {
  Job job;
  auto f = [&]<class T>(const char*, T Job::*m, const FieldInfo&) { Perturb::apply(job.*m); };
  Job::sections(f);
  job.quality.weights = {0.1, 0.2, 0.3, 0.3, 0.1};  // they must still sum to 1
  job.hold.load = 7.5;
  return job;
}

// The names of the fields where a and b differ ("finger.shape.tip_radius"); with `all`, of
// every field.
template <Described S>
void differences(const S& a, const S& b, const std::string& prefix, bool all, std::vector<std::string>& out) {
  auto f = [&]<class T>(const char* name, T S::*m, const FieldInfo&) {
    if constexpr (Described<T>) differences(a.*m, b.*m, prefix + name + ".", all, out);
    else if (all || !(a.*m == b.*m)) out.push_back(prefix + name);
  };
  S::fields(f);
}

std::vector<std::string> job_differences(const Job& a, const Job& b, bool all = false) {
  std::vector<std::string> out;
  auto f = [&]<class T>(const char* name, T Job::*m, const FieldInfo&) {
    differences(a.*m, b.*m, std::string(name) + ".", all, out);
  };
  Job::sections(f);
  return out;
}

// Every field as the job file names it ("finger.tip_radius", "gripper.opening.min").
template <Described S>
void file_names(const std::string& prefix, std::vector<std::string>& out) {
  auto f = [&]<class T>(const char* name, T S::*, const FieldInfo& info) {
    if constexpr (Described<T> && !std::is_same_v<T, RangeSpec>) {
      file_names<T>(info.inline_in_file ? prefix : prefix + name + ".", out);
    } else {
      out.push_back(prefix + name);
    }
  };
  S::fields(f);
}

std::vector<std::string> job_file_names() {
  std::vector<std::string> out;
  auto f = [&]<class T>(const char* name, T Job::*, const FieldInfo&) { file_names<T>(std::string(name) + ".", out); };
  Job::sections(f);
  return out;
}

std::string number_text(double v) {
  std::ostringstream ss;
  ss.precision(17);
  ss << v;
  return ss.str();
}

// The job file of `job`'s settings, written from the field lists (a test's writer, block style).
template <Described S>
void yaml_of(const S& s, int indent, std::string& out) {
  const std::string pad(static_cast<std::size_t>(indent), ' ');
  std::string open_group;
  auto f = [&]<class T>(const char* name, T S::*m, const FieldInfo& info) {
    const T& v = s.*m;
    std::string key = name;
    std::string p = pad;
    if (const auto dot = key.find('.'); dot != std::string::npos) {
      const std::string group = key.substr(0, dot);
      if (group != open_group) out += pad + group + ":\n";
      open_group = group;
      key = key.substr(dot + 1);
      p += "  ";
    } else {
      open_group.clear();
    }
    if constexpr (std::is_same_v<T, RangeSpec>) {
      out += p + key + ": {from: " + number_text(v.from) + ", to: " + number_text(v.to) + ", step: " +
             number_text(v.step) + "}\n";
    } else if constexpr (Described<T>) {
      if (info.inline_in_file) {
        yaml_of(v, indent, out);
      } else {
        out += p + key + ":\n";
        yaml_of(v, indent + 2, out);
      }
    } else if constexpr (std::is_same_v<T, std::optional<bool>>) {
      out += p + key + ": " + (v ? (*v ? "true" : "false") : "null") + "\n";
    } else if constexpr (IsOpt<T>::value) {
      out += p + key + ": " + (v ? number_text(*v) : "null") + "\n";
    } else if constexpr (std::is_same_v<T, std::string>) {
      out += p + key + ": " + v + "\n";
    } else if constexpr (std::is_same_v<T, std::vector<double>>) {
      std::string list;
      for (double x : v) list += (list.empty() ? "" : ", ") + number_text(x);
      out += p + key + ": [" + list + "]\n";
    } else if constexpr (std::is_same_v<T, ParamSpace>) {
      std::string list;
      for (double x : v.values) list += (list.empty() ? "" : ", ") + number_text(x);
      out += p + key + ": " + (v.values.empty() ? "null" : v.single() ? list : "[" + list + "]") + "\n";
    } else if constexpr (std::is_floating_point_v<T>) {
      out += p + key + ": " + number_text(v) + "\n";
    } else {
      out += p + key + ": " + std::to_string(v) + "\n";
    }
  };
  S::fields(f);
}

std::string job_yaml(const Job& job) {
  std::string out;
  auto f = [&]<class T>(const char* name, T Job::*m, const FieldInfo&) {
    out += std::string(name) + ":\n";
    yaml_of(job.*m, 2, out);
  };
  Job::sections(f);
  return out + "parts:\n  - name: a\n    file: a.stl\n    mass: 30\n";
}

Job from_settings_json(const nlohmann::json& j) {
  Job job;
  auto f = [&]<class T>(const char* name, T Job::*m, const FieldInfo&) {
    // optimiser is written only when it is not the grid (issue 17 §3): absent, the default.
    if (std::string(name) == "optimiser" && !j.contains(name)) return;
    fields_from_json(j.at(name), job.*m, std::string("settings.") + name);
  };
  Job::sections(f);
  return job;
}

TEST(JobFields, EveryFieldDiffersInThePerturbedJob) {
  // The round trips below prove something only if every field moved.
  const std::vector<std::string> every = job_differences(Job{}, Job{}, true);
  EXPECT_EQ(job_differences(Job{}, perturbed_job()), every);
  EXPECT_GE(every.size(), 35u);
  EXPECT_GE(job_file_names().size(), 31u);
}

TEST(JobFields, EveryFieldRoundTripsYamlToJobToJsonToJob) {
  const Job want = perturbed_job();
  const Job read = parse_job(job_yaml(want), "job.yaml", "/jobs");
  EXPECT_EQ(job_differences(want, read), std::vector<std::string>{}) << job_yaml(want);
  const Job back = from_settings_json(job_settings_json(read));
  EXPECT_EQ(job_differences(read, back), std::vector<std::string>{});
}

TEST(JobFields, TheSettingsJsonOfTheDefaultsReadsBackAsTheDefaults) {
  Job job;
  job.finger.d_f_max = job.finger.effective_d_f_max();  // stored as the value in force
  const nlohmann::json j = job_settings_json(job);
  Job back = from_settings_json(j);
  EXPECT_EQ(back.gripper.opening_min, 0.0);  // physical: the Franka Hand's stroke, stored
  EXPECT_EQ(back.gripper.opening_max, 80.0);
  EXPECT_EQ(back.quality.robustness.contact_check, true);  // physical's default, stored (SPEC §11.4)
  EXPECT_EQ(back.grasp_space.theta_solve, true);            // physical's default, stored when on (issue 17 §2)
  EXPECT_EQ(back.quality.weights.hold, kPhysicalHoldWeight);  // physical's default, stored (SPEC §11.5)
  EXPECT_EQ(back.quality.weights.fc, 0.25 * (1 - kPhysicalHoldWeight));
  back.gripper.opening_min = back.gripper.opening_max = std::nullopt;
  back.quality.robustness.contact_check = std::nullopt;
  back.grasp_space.theta_solve = std::nullopt;
  back.quality.weights = job.quality.weights;
  EXPECT_EQ(job_differences(job, back), std::vector<std::string>{});
  // Under paper the value in force is false; an explicit value is kept under either method.
  Job paper = job;
  paper.method = Method::paper;
  EXPECT_EQ(from_settings_json(job_settings_json(paper)).quality.robustness.contact_check, false);
  EXPECT_EQ(from_settings_json(job_settings_json(paper)).quality.weights.hold, 0.0);
  EXPECT_EQ(from_settings_json(job_settings_json(paper)).quality.weights.fc, 0.25);
  // θ solving is written only when on, so that a paper run's settings stay as they were.
  EXPECT_FALSE(job_settings_json(paper)["grasp_space"].contains("theta_solve"));
  paper.quality.robustness.contact_check = true;
  EXPECT_EQ(from_settings_json(job_settings_json(paper)).quality.robustness.contact_check, true);
  // A run stored before a key existed reads it as the default; a key of the wrong kind is named.
  nlohmann::json old = j;
  old["finger"].erase("shape");
  old["quality"].erase("gravity");
  const std::vector<std::string> opening = {"grasp_space.theta_solve", "gripper.opening.min", "gripper.opening.max", "quality.weights.fc",
                                            "quality.weights.com",  "quality.weights.r",   "quality.weights.v",
                                            "quality.weights.hold", "quality.robustness.contact_check"};
  EXPECT_EQ(job_differences(job, from_settings_json(old)), opening);
  // A store written before contact_check existed reads it as unset: the method's default.
  nlohmann::json older = j;
  older["quality"]["robustness"].erase("contact_check");
  EXPECT_EQ(from_settings_json(older).quality.robustness.contact_check, std::nullopt);
  older["quality"]["robustness"]["contact_check"] = 1;
  try {
    (void)from_settings_json(older);
    ADD_FAILURE() << "a number contact_check was read";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "settings.quality.robustness.contact_check: expected true, false or null, found 1");
  }
  old["finger"]["tip_depth"] = "deep";
  try {
    (void)from_settings_json(old);
    ADD_FAILURE() << "a text tip_depth was read";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "settings.finger.tip_depth: expected a number, a list of numbers or null, found \"deep\"");
  }
}

TEST(JobFields, PrintedDefaultsNameEveryFieldAndParseBackToTheDefaults) {
  const std::string text = default_job_yaml();
  for (const std::string& name : job_file_names()) {
    const std::string key = name.substr(name.rfind('.') + 1);
    EXPECT_NE(text.find(key + ":"), std::string::npos) << name << " is not in the printed defaults";
  }
  const Job printed = parse_job(text, "defaults.yaml", "/d");
  EXPECT_EQ(job_differences(Job{}, printed), std::vector<std::string>{});
}

TEST(JobFields, ContactCheckIsTrueFalseOrNull) {
  const std::string parts = "parts:\n  - name: a\n    file: a.stl\n    mass: 30\n";
  for (const auto& [text, want] : {std::pair<const char*, std::optional<bool>>{"true", true}, {"false", false},
                                   {"null", std::nullopt}, {"~", std::nullopt}}) {
    const Job job = parse_job("quality: {robustness: {contact_check: " + std::string(text) + "}}\n" + parts, "job.yaml", "/j");
    EXPECT_EQ(job.quality.robustness.contact_check, want) << text;
  }
  EXPECT_EQ(test::job_error("quality: {robustness: {contact_check: yes}}\n" + parts),
            "job.yaml:1: quality.robustness.contact_check: expected true, false or null (the method's default), "
            "found 'yes'");
  EXPECT_EQ(test::job_error("quality: {robustness: {contact_check: [1]}}\n" + parts),
            "job.yaml:1: quality.robustness.contact_check: expected true, false or null (the method's default), "
            "found a list");
  // The value in force: the method's default unless given, and a given value under either method.
  RobustnessSettings r;
  EXPECT_TRUE(r.effective_contact_check(Method::physical));
  EXPECT_FALSE(r.effective_contact_check(Method::paper));
  r.contact_check = true;
  EXPECT_TRUE(r.effective_contact_check(Method::paper));
  r.contact_check = false;
  EXPECT_FALSE(r.effective_contact_check(Method::physical));
}

TEST(JobFields, UnknownKeysListTheFieldsInFileOrder) {
  EXPECT_EQ(test::job_error("finger: {zzzzzzzzzzzz: 1}\nparts: []\n"),
            "job.yaml:1: finger.zzzzzzzzzzzz: unknown key 'zzzzzzzzzzzz'; valid keys here: d_f d_f_max tip_depth offset tips_1 d_1 "
            "contact_tolerance point_cloud_radius tip_radius tip_height base_length base_width base_height mount flat");
  EXPECT_EQ(test::job_error("gripper: {opening: {mid: 1}}\nparts: []\n"),
            "job.yaml:1: gripper.opening.mid: unknown key 'mid'; did you mean 'min'?");
  EXPECT_EQ(test::job_error("gripper:\nparts:\n  - name: a\n    file: a.stl\n    mass: 30\n"), "");
}

}  // namespace
}  // namespace fingerforge
