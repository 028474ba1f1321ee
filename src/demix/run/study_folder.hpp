// What a study folder holds and what `demix paper` or `demix sweep` does with
// it (README.md, "Studies"): study.json's record of the earlier sessions, the
// plan (start, continue, or nothing to do) or a refusal, and the lock that
// keeps one study per folder.
#pragma once

#include <map>
#include <string>

#include "demix/io/folder_lock.hpp"
#include "demix/run/sweep.hpp"

namespace demix {

inline constexpr const char* kStudyFile = "study.json";
inline constexpr const char* kReportFile = "report.html";

/// The file a complete study of `command` ends with: report.html for
/// `paper`, sweep.json for `sweep`.
const char* report_file(const std::string& command);

/// A run's log in DIR/logs: "mu0.2/seed1" logs to "mu0.2_seed1.log".
std::string log_file(const std::string& run);

/// The folder name of a study's run, e.g. "mu0.2".
std::string run_label(double mu);

/// Whether a run folder holds a run that can be continued or is complete.
bool run_started(const std::string& dir);

/// A scenario's text as a fingerprint (hex FNV-1a 64), "" when unreadable.
std::string scenario_fingerprint(const std::string& file);

/// What study.json says of the sessions before this one.
struct StudyRecord {
  bool has_options = false;  ///< false: made by an older demix, or damaged
  StudyOptions options;
  std::string scenario_fingerprint;
  std::string status;  ///< running (or killed), stopped, failed, complete
  int sessions = 0;
  double wall_seconds = 0.0;
  std::map<std::string, double> run_wall_seconds;  ///< by run ("mu0.2", "mu0.2/seed1")
};

struct StudyPlan {
  enum class What { kStart, kContinue, kNothing } what = What::kStart;
  StudyOptions options;  ///< those of the study
  StudyRecord before;    ///< of the earlier sessions (kContinue)
  /// A continued study asked for more seeds than it was started with: its
  /// runs are kept and the new seeds' runs added.
  bool grows() const {
    return what == What::kContinue && before.has_options && options.seeds > before.options.seeds;
  }
};

/// What to do with opt.out_dir. Throws InputError for a folder or options it
/// refuses (another study's options, fewer seeds, a foreign folder, a changed
/// scenario...).
StudyPlan plan_study(const StudyRequest& req);

/// A one-seed study grown to several seeds: each point's run folder P (and
/// its log) becomes the first seed's, P/seed0, whose seed it is. Each move
/// is two renames (P to P.seeds/seed0, then P.seeds to P); one that was
/// interrupted between them is finished. `runs` are the grown study's.
void regroup_into_seeds(const std::string& dir, const std::vector<StudyRun>& runs,
                        StudyRecord& before);

/// One study at a time in a folder: an exclusive claim on the folder
/// (created if need be; io/folder_lock.hpp), held while this object lives. A folder it created
/// and nothing was written into (the study was refused) goes again.
class StudyLock {
 public:
  explicit StudyLock(const StudyRequest& req);
  ~StudyLock();
  StudyLock(const StudyLock&) = delete;
  StudyLock& operator=(const StudyLock&) = delete;

 private:
  void remove_if_created() const;
  std::string dir_;
  bool created_ = false;
  FolderLock claim_;
};

}  // namespace demix
