#include "tissueq/learning/policy_file.hpp"

#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <vector>

#include "tissueq/rt/bounded_read.hpp"

namespace tissueq::learning {

namespace {

using nlohmann::json;

[[noreturn]] void fail(const std::string& source, const std::string& field,
                       const std::string& what) {
  throw PolicyError(source + ": " + field + ": " + what);
}

const json& field(const json& j, const std::string& source, const char* name) {
  const auto it = j.find(name);
  if (it == j.end()) fail(source, name, "missing");
  return *it;
}

// 'text' (built with += : GCC 12 warns falsely on "'" + std::string).
std::string quoted(const std::string& text) {
  std::string q;
  q += '\'';
  q += text;
  q += '\'';
  return q;
}

double finite_number(const json& j, const std::string& source, const std::string& name) {
  if (!j.is_number())
    fail(source, name, "not a number (NaN or infinite values are written as null)");
  const double v = j.get<double>();
  if (!std::isfinite(v)) fail(source, name, "NaN or infinite");
  return v;
}

std::string text_of(const json& j, const std::string& source, const char* name) {
  const json& v = field(j, source, name);
  if (!v.is_string()) fail(source, name, "not a string");
  return v.get<std::string>();
}

int int_of(const json& j, const std::string& source, const char* name) {
  const json& v = field(j, source, name);
  if (!v.is_number_integer()) fail(source, name, "not an integer");
  return v.get<int>();
}

json body_of(const Policy& p) {
  for (int i = 0; i < kFeatures; ++i)
    if (!std::isfinite(p.weights(i)))
      throw PolicyError("policy: weights[" + std::to_string(i) + "]: NaN or infinite, not written");
  if (!std::isfinite(p.features.success_reward) || !std::isfinite(p.features.error_scale_px) ||
      !std::isfinite(p.gamma))
    throw PolicyError("policy: thresholds: NaN or infinite, not written");
  json w = json::array();
  for (int i = 0; i < kFeatures; ++i) w.push_back(p.weights(i));
  return json{
      {"format", std::string(kPolicyFormat)},
      {"format_version", kPolicyFormatVersion},
      {"feature_set", std::string(kFeatureSetId)},
      {"action_set", std::string(kActionSetId)},
      {"weights", w},
      {"success_reward", p.features.success_reward},
      {"error_scale_px", p.features.error_scale_px},
      {"gamma", p.gamma},
      {"training",
       {{"scene", p.training.scene},
        {"seed", p.training.seed},
        {"episodes", p.training.episodes},
        {"actions_per_episode", p.training.actions_per_episode},
        {"git_revision", p.training.git_revision},
        {"image_width", p.training.image_width},
        {"image_height", p.training.image_height}}},
  };
}

}  // namespace

Policy policy_of(const QLearner& learner, const PolicyTraining& training) {
  Policy p;
  p.weights = learner.weights();
  p.features = learner.config().features;
  p.gamma = learner.config().gamma;
  p.training = training;
  return p;
}

LearnerConfig config_for(const Policy& p, LearnerConfig base) {
  base.features = p.features;
  base.gamma = p.gamma;
  return base;
}

std::string fnv1a64_hex(std::string_view bytes) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (const char c : bytes) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ULL;
  }
  char buf[32];
  std::snprintf(buf, sizeof(buf), "fnv1a64:%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::string policy_to_json(const Policy& p) {
  json j = body_of(p);
  j["checksum"] = fnv1a64_hex(j.dump());
  return j.dump(2) + "\n";
}

namespace {

// nlohmann-json keeps the last of two equal keys; this callback sees each key
// as it is read and refuses the second: "<source>: training.seed: duplicate key".
json::parser_callback_t refuse_duplicate_keys(const std::string& source) {
  struct Level {
    std::set<std::string> keys;
    std::string current;
  };
  auto levels = std::make_shared<std::vector<Level>>();
  return [levels, source](int, json::parse_event_t event, json& parsed) {
    if (event == json::parse_event_t::object_start) levels->emplace_back();
    if (event == json::parse_event_t::object_end && !levels->empty()) levels->pop_back();
    if (event == json::parse_event_t::key && !levels->empty()) {
      std::string key = parsed.get<std::string>();
      Level& l = levels->back();
      std::string path;
      for (std::size_t i = 0; i + 1 < levels->size(); ++i) path += (*levels)[i].current + ".";
      if (!l.keys.insert(key).second) fail(source, path + key, "duplicate key");
      l.current = std::move(key);
    }
    return true;
  };
}

}  // namespace

Policy policy_from_json(std::string_view text, const std::string& source) {
  json j;
  try {
    j = json::parse(text.begin(), text.end(), refuse_duplicate_keys(source));
  } catch (const json::exception& e) {  // parse_error, and out_of_range for 1e999
    fail(source, "json", std::string("not valid JSON: ") + e.what());
  }
  if (!j.is_object()) fail(source, "json", "not a JSON object");
  if (text_of(j, source, "format") != kPolicyFormat)
    fail(source, "format", quoted(j["format"].get<std::string>()) + " is not a tissueq policy");
  const json& version = field(j, source, "format_version");
  if (!version.is_number_integer() || version.get<long long>() != kPolicyFormatVersion)
    fail(source, "format_version",
         version.dump() + " is not supported (this build reads " +
             std::to_string(kPolicyFormatVersion) + ")");
  const std::string fs = text_of(j, source, "feature_set");
  if (fs != kFeatureSetId)
    fail(source, "feature_set",
         quoted(fs) + " is unknown (this build has " + quoted(std::string(kFeatureSetId)) + ")");
  const std::string as = text_of(j, source, "action_set");
  if (as != kActionSetId)
    fail(source, "action_set",
         quoted(as) + " is unknown (this build has " + quoted(std::string(kActionSetId)) + ")");

  Policy p;
  const json& w = field(j, source, "weights");
  if (!w.is_array()) fail(source, "weights", "not an array");
  if (w.size() != static_cast<std::size_t>(kFeatures))
    fail(source, "weights",
         "expected " + std::to_string(kFeatures) + " numbers, found " + std::to_string(w.size()));
  for (int i = 0; i < kFeatures; ++i)
    p.weights(i) =
        finite_number(w[static_cast<std::size_t>(i)], source, "weights[" + std::to_string(i) + "]");

  p.features.success_reward =
      finite_number(field(j, source, "success_reward"), source, "success_reward");
  p.features.error_scale_px =
      finite_number(field(j, source, "error_scale_px"), source, "error_scale_px");
  if (!p.features.valid()) fail(source, "success_reward/error_scale_px", "must be positive");
  p.gamma = finite_number(field(j, source, "gamma"), source, "gamma");
  if (!(p.gamma >= 0.0 && p.gamma < 1.0)) fail(source, "gamma", "must be in [0, 1)");

  const json& t = field(j, source, "training");
  if (!t.is_object()) fail(source, "training", "not an object");
  const std::string ts = source;
  p.training.scene = text_of(t, ts, "scene");
  const json& seed = field(t, ts, "seed");
  if (!seed.is_number_unsigned() && !(seed.is_number_integer() && seed.get<long long>() >= 0))
    fail(source, "training.seed", "not a non-negative integer");
  p.training.seed = seed.get<std::uint64_t>();
  p.training.episodes = int_of(t, ts, "episodes");
  p.training.actions_per_episode = int_of(t, ts, "actions_per_episode");
  p.training.git_revision = text_of(t, ts, "git_revision");
  // Added later, optional: the camera resolution the TTP pixels came from.
  if (t.contains("image_width") || t.contains("image_height")) {
    p.training.image_width = int_of(t, ts, "image_width");
    p.training.image_height = int_of(t, ts, "image_height");
    if (p.training.image_width < 0 || p.training.image_height < 0)
      fail(source, "training.image_width/height", "must be >= 0");
  }

  const std::string stated = text_of(j, source, "checksum");
  json body = j;
  body.erase("checksum");
  const std::string actual = fnv1a64_hex(body.dump());
  if (stated != actual)
    fail(source, "checksum",
         "mismatch (file says " + stated + ", content gives " + actual +
             "): the file was edited or corrupted");
  return p;
}

void save_policy(const std::filesystem::path& path, const Policy& p) {
  const std::string text = policy_to_json(p);
  const std::filesystem::path tmp = path.string() + ".tmp." + std::to_string(::getpid());
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (f == nullptr) throw PolicyError(tmp.string() + ": cannot create: " + std::strerror(errno));
  const bool written = std::fwrite(text.data(), 1, text.size(), f) == text.size() &&
                       std::fflush(f) == 0 && ::fsync(::fileno(f)) == 0;
  const int err = errno;
  const bool closed = std::fclose(f) == 0;
  if (!written || !closed) {
    std::remove(tmp.c_str());
    throw PolicyError(tmp.string() + ": cannot write: " + std::strerror(err));
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int rerr = errno;
    std::remove(tmp.c_str());
    throw PolicyError(path.string() + ": cannot rename into place: " + std::strerror(rerr));
  }
}

Policy load_policy(const std::filesystem::path& path) {
  std::string text;
  const std::string error = rt::read_file_bounded(path.string(), text);
  if (!error.empty()) throw PolicyError(path.string() + ": " + error);
  return policy_from_json(text, path.string());
}

}  // namespace tissueq::learning
