#include "demix/run/study_folder.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "demix/core/error.hpp"
#include "demix/io/atomic_file.hpp"
#include "demix/io/binary.hpp"
#include "demix/io/json.hpp"
#include "demix/run/checkpoint.hpp"

namespace demix {

namespace fs = std::filesystem;

std::string run_label(double mu) {
  return fmt::format("mu{:g}", mu);
}

bool run_started(const std::string& dir) {
  std::error_code ec;
  return fs::exists(fs::path(dir) / kCheckpointFile, ec) ||
         fs::exists(fs::path(dir) / "summary.json", ec);
}

namespace {

std::string read_text(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream buf;
  buf << in.rdbuf();
  return buf.str();
}

// --- study.json: the record of the study's sessions ---

/// The options a study.json records; a study.json of an older demix records
/// neither the command (a paper study), the seeds (1) nor a grid (none).
std::optional<StudyOptions> options_of(const Json& j) {
  const Json* scenario = j.find("scenario");
  const Json* quick = j.find("quick");
  const Json* set = j.find("set");
  if (!scenario || !scenario->as_string() || !quick || !quick->as_bool() || !set ||
      !set->as_array())
    return std::nullopt;
  StudyOptions o;
  o.scenario = *scenario->as_string();
  o.quick = *quick->as_bool();
  for (const Json& s : *set->as_array()) {
    if (!s.as_string()) return std::nullopt;
    o.overrides.push_back(*s.as_string());
  }
  if (const Json* c = j.find("command"); c && c->as_string()) o.command = *c->as_string();
  if (const Json* k = j.find("seeds"); k && k->as_number()) o.seeds = int(*k->as_number());
  if (const Json* vary = j.find("vary"); vary && vary->as_array())
    for (const Json& v : *vary->as_array()) {
      const Json* key = v.find("key");
      const Json* values = v.find("values");
      if (!key || !key->as_string() || !values || !values->as_array()) return std::nullopt;
      Vary x{*key->as_string(), {}};
      for (const Json& value : *values->as_array()) {
        if (!value.as_string()) return std::nullopt;
        x.values.push_back(*value.as_string());
      }
      o.vary.push_back(x);
    }
  return o;
}

StudyRecord read_record(const fs::path& file) {
  StudyRecord r;
  Json j;
  try {
    j = Json::parse(read_text(file), file.string());
  } catch (const InputError&) {
    return r;  // not ours to read: as if it recorded nothing
  }
  const auto text = [&](const Json* v) { return v && v->as_string() ? *v->as_string() : ""; };
  const auto number = [&](const Json* v) { return v && v->as_number() ? *v->as_number() : 0.0; };
  if (const Json* o = j.find("options"); o && options_of(*o)) {
    r.has_options = true;
    r.options = *options_of(*o);
    r.scenario_fingerprint = text(o->find("scenario_fnv1a64"));
  }
  r.status = text(j.find("status"));
  r.sessions = int(number(j.find("sessions")));
  r.wall_seconds = number(j.find("wall_seconds"));
  if (const Json* runs = j.find("runs"); runs && runs->as_array())
    for (const Json& run : *runs->as_array()) {
      const Json* mu = run.find("friction");  // an older demix's record
      const std::string name =
          mu && mu->as_number() ? run_label(*mu->as_number()) : text(run.find("name"));
      if (!name.empty()) r.run_wall_seconds[name] = number(run.find("wall_seconds"));
    }
  return r;
}

// --- what the folder holds, and what to do with it ---

enum class Holds {
  kNothing,     ///< no folder, or an empty one
  kStudy,       ///< a study whose study.json records its options
  kUnrecorded,  ///< a study without recorded options (an older demix's)
  kOther,       ///< something else
};

/// Whether a folder, or one of its subfolders (a run's seeds), holds a run.
bool holds_run(const fs::path& dir) {
  if (run_started(dir.string())) return true;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.is_directory(ec) && run_started(e.path().string())) return true;
  return false;
}

Holds inspect(const StudyRequest& req, StudyRecord& record) {
  const fs::path dir(req.out_dir);
  std::error_code ec;
  if (!fs::exists(dir, ec) || fs::is_empty(dir, ec)) return Holds::kNothing;
  if (fs::exists(dir / kStudyFile, ec)) {
    record = read_record(dir / kStudyFile);
    return record.has_options ? Holds::kStudy : Holds::kUnrecorded;
  }
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.is_directory(ec) && holds_run(e.path())) return Holds::kUnrecorded;
  return Holds::kOther;
}

bool same_file(const std::string& a, const std::string& b) {
  std::error_code ec;
  return a == b || fs::weakly_canonical(a, ec) == fs::weakly_canonical(b, ec);
}

std::string sets_text(const std::vector<std::string>& sets) {
  if (sets.empty()) return "no --set";
  std::string s;
  for (const auto& o : sets)
    s += fmt::format("{}--set {}", s.empty() ? "" : " ", o);
  return s;
}

std::string vary_text(const std::vector<Vary>& vary) {
  if (vary.empty()) return "no --vary";
  std::string s;
  for (const Vary& v : vary) {
    std::string values;
    for (const auto& x : v.values)
      values += (values.empty() ? "" : ",") + x;
    s += fmt::format("{}--vary {}={}", s.empty() ? "" : " ", v.key, values);
  }
  return s;
}

/// How `asked` differs from the study's options `had`, in command-line words;
/// only the options `compare` selects.
std::string differences(const StudyOptions& asked, const StudyOptions& had,
                        const StudyRequest::Given& compare) {
  std::vector<std::string> d;
  if (asked.command != had.command)
    d.push_back(
        fmt::format("demix {} (the folder holds a study of demix {})", asked.command, had.command));
  if (compare.scenario && !same_file(asked.scenario, had.scenario))
    d.push_back(fmt::format("--scenario {} (the study's: {})", asked.scenario, had.scenario));
  if (compare.quick && asked.quick != had.quick)
    d.push_back(asked.quick ? "--quick (the study was started without it)"
                            : "no --quick (the study was started with it)");
  if (compare.overrides && asked.overrides != had.overrides)
    d.push_back(
        fmt::format("{} (the study's: {})", sets_text(asked.overrides), sets_text(had.overrides)));
  if (compare.seeds && asked.seeds < had.seeds)  // more seeds grow the study
    d.push_back(fmt::format("--seeds {} (the study's: --seeds {})", asked.seeds, had.seeds));
  if (compare.vary && asked.vary != had.vary)
    d.push_back(fmt::format("{} (the study's: {})", vary_text(asked.vary), vary_text(had.vary)));
  std::string s;
  for (const auto& x : d)
    s += (s.empty() ? "" : "; ") + x;
  return s;
}

/// The options to continue the folder's study with: with --resume, the
/// recorded ones (the command line may repeat them, not contradict them);
/// otherwise the command line's, which must be the study's.
StudyOptions agreed_options(const StudyRequest& req, const StudyRecord& record) {
  const std::string& dir = req.out_dir;
  const std::string& cmd = record.options.command;
  if (req.study.command != cmd)
    throw InputError(fmt::format(
        "{} holds a study of demix {}, not of demix {}: continue it with demix {} --out {} "
        "--resume, replace it with --overwrite, or choose another --out",
        dir, cmd, req.study.command, cmd, dir));
  if (req.resume) {
    const std::string d = differences(req.study, record.options, req.given);
    if (!d.empty())
      throw InputError(
          fmt::format("{}: options that contradict the study's: {}. Leave them out to continue "
                      "the study as it was started (demix {} --out {} --resume), or replace "
                      "it with --overwrite",
                      dir, d, cmd, dir));
    StudyOptions o = record.options;
    if (req.given.seeds) o.seeds = req.study.seeds;
    return o;
  }
  const std::string d = differences(req.study, record.options, {true, true, true, true, true});
  if (!d.empty())
    throw InputError(fmt::format(
        "{} holds a study started with other options: {}. Continue it as it was started with "
        "demix {} --out {} --resume, replace it with --overwrite, or choose another --out",
        dir, d, cmd, dir));
  StudyOptions o = record.options;
  o.seeds = req.study.seeds;
  return o;
}

}  // namespace

std::string scenario_fingerprint(const std::string& file) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) return "";
  return fmt::format("{:016x}", fnv1a64(read_text(file)));
}

std::string log_file(const std::string& run) {
  std::string s = run;
  std::replace(s.begin(), s.end(), '/', '_');
  return s + ".log";
}

const char* report_file(const std::string& command) {
  return command == "sweep" ? "sweep.json" : kReportFile;
}

StudyPlan plan_study(const StudyRequest& opt) {
  const std::string& dir = opt.out_dir;
  StudyRecord record;
  const Holds holds = inspect(opt, record);
  if (opt.overwrite) return {StudyPlan::What::kStart, opt.study, {}};
  switch (holds) {
    case Holds::kNothing:
      if (opt.resume) throw InputError(fmt::format("{}: no study to resume (empty folder)", dir));
      return {StudyPlan::What::kStart, opt.study, {}};
    case Holds::kOther:
      throw InputError(fmt::format(
          "{} is not empty and holds no study (no {}): choose another --out, or --overwrite to "
          "write the study into it (its other files are kept)",
          dir, kStudyFile));
    case Holds::kUnrecorded:
      if (!opt.resume)
        throw InputError(fmt::format(
            "{} holds a study whose options are not recorded (made by an older demix): continue "
            "it with demix paper --out {} --resume and the options it was started with, or "
            "replace it with --overwrite",
            dir, dir));
      return {StudyPlan::What::kContinue, opt.study, record};
    case Holds::kStudy:
      break;
  }
  StudyPlan plan{StudyPlan::What::kContinue, agreed_options(opt, record), record};
  if (!record.scenario_fingerprint.empty() &&
      scenario_fingerprint(plan.options.scenario) != record.scenario_fingerprint)
    throw InputError(fmt::format(
        "{}: the scenario {} changed since the study was started, so that runs started again "
        "would not match the others; restore it, or replace the study with --overwrite",
        dir, plan.options.scenario));
  std::error_code ec;
  if (record.status == "complete" && !plan.grows() &&
      fs::exists(fs::path(dir) / report_file(plan.options.command), ec))
    plan.what = StudyPlan::What::kNothing;
  return plan;
}

namespace {

/// A complete run moved to `dir`: its summary.json's output.dir says so.
void point_summary_to(const fs::path& dir) {
  std::error_code ec;
  const fs::path file = dir / "summary.json";
  if (!fs::exists(file, ec)) return;
  Json j = Json::parse(read_text(file), file.string());
  const Json* sc = j.find("scenario");
  if (!sc || !sc->find("output")) return;
  j["scenario"]["output"]["dir"] = dir.string();
  write_file_atomically(file.string(), j.dump());
}

}  // namespace

void regroup_into_seeds(const std::string& dir, const std::vector<StudyRun>& runs,
                        StudyRecord& before) {
  const fs::path root(dir);
  for (const StudyRun& r : runs) {
    if (r.seed_index != 0) continue;
    const std::string point = r.name.substr(0, r.name.rfind("/seed"));
    const fs::path from = root / point, moving = root / (point + ".seeds");
    std::error_code ec;
    if (run_started(from.string())) {  // a run directly in P: the one-seed layout
      fs::create_directories(moving, ec);
      if (!ec) fs::rename(from, moving / "seed0", ec);
      if (ec)
        throw RunError(fmt::format("cannot move the run {} to {}: {}", from.string(),
                                   (moving / "seed0").string(), ec.message()));
    }
    if (fs::exists(moving, ec)) {
      fs::remove(from, ec);  // an empty folder left where the run was; a full one stays
      fs::rename(moving, from, ec);
      if (ec)
        throw RunError(
            fmt::format("cannot move {} to {}: {}", moving.string(), from.string(), ec.message()));
      point_summary_to(root / r.name);
    }
    const fs::path logs = root / "logs";
    if (fs::exists(logs / log_file(point), ec) && !fs::exists(logs / log_file(r.name), ec))
      fs::rename(logs / log_file(point), logs / log_file(r.name), ec);
    if (const auto w = before.run_wall_seconds.find(point); w != before.run_wall_seconds.end()) {
      before.run_wall_seconds[r.name] = w->second;
      before.run_wall_seconds.erase(point);
    }
  }
}

StudyLock::StudyLock(const StudyRequest& opt) {
  std::error_code ec;
  if (fs::exists(opt.out_dir, ec) && !fs::is_directory(opt.out_dir, ec))
    throw InputError(fmt::format("{} exists and is not a folder", opt.out_dir));
  if (opt.resume && !fs::is_directory(opt.out_dir, ec))
    throw InputError(fmt::format("{}: no study to resume (no such folder)", opt.out_dir));
  created_ = fs::create_directories(opt.out_dir, ec);
  dir_ = opt.out_dir;
  if (ec) throw RunError(fmt::format("cannot create the folder {}: {}", opt.out_dir, ec.message()));
  try {
    claim_ = FolderLock(opt.out_dir, "a demix paper or demix sweep");
  } catch (...) {
    remove_if_created();
    throw;
  }
}

void StudyLock::remove_if_created() const {
  std::error_code ec;
  if (created_ && fs::is_empty(dir_, ec)) fs::remove(dir_, ec);
}

StudyLock::~StudyLock() {
  claim_ = FolderLock();  // released before the folder may go
  remove_if_created();
}

}  // namespace demix
