#include "run/output_names.h"

#include <optional>
#include <set>

#include "run/backends.h"

namespace formation {
namespace fs = std::filesystem;
namespace {

enum class EntryKind {
  kFile,
  kRun,
  kComparison,
  kCase,
  kSweep,
  kFrames,
  kCases,
  kSlurm,
  kIdentification
};

bool StartsWith(const std::string& text, const char* prefix) { return text.rfind(prefix, 0) == 0; }
bool EndsWith(const std::string& text, const std::string& suffix) {
  return text.size() >= suffix.size() &&
         text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

bool IsFrameName(const std::string& name) {
  if (!StartsWith(name, "frame_") || !EndsWith(name, ".png")) return false;
  const std::string digits = name.substr(6, name.size() - 10);
  return !digits.empty() && digits.find_first_not_of("0123456789") == std::string::npos;
}

bool IsBackendName(const std::string& name) {
  for (const Backend& backend : Backends()) {
    if (backend.name == name) return true;
  }
  return false;
}

// The figures of plot_run.py: a run's six and a comparison's deviation.
bool IsRunFigure(const std::string& name) {
  static const std::set<std::string> figures = {"trajectories.png",     "formation_distances.png",
                                                "formation_angles.png", "speed_commands.png",
                                                "heading_commands.png", "tracking_errors.png",
                                                "deviation.png"};
  return figures.count(name) > 0;
}

bool IsRunFile(const std::string& name) {
  static const std::set<std::string> files = {"scene.yaml", "summary.json", "timing.json",
                                              "trajectory.csv", "perceived.csv"};
  if (files.count(name) || IsRunFigure(name) || EndsWith(name, ".mp4")) return true;
  for (const Backend& backend : Backends()) {
    for (const std::string& log : backend.log_files) {
      if (log == name) return true;
    }
  }
  return false;
}

// What `name` is inside a directory of `kind`, or nothing when the project never writes it.
std::optional<EntryKind> KnownEntry(EntryKind kind, const std::string& name, bool directory) {
  if (name == kLockName || name == kUnfinishedName || IsTemporaryName(name)) {
    // A temporary directory is a case or a backend's run being written: checked as a case.
    return directory ? EntryKind::kCase : EntryKind::kFile;
  }
  const auto file = [&](bool known) -> std::optional<EntryKind> {
    return known && !directory ? std::optional<EntryKind>(EntryKind::kFile) : std::nullopt;
  };
  const auto subdirectory = [&](bool known, EntryKind as) -> std::optional<EntryKind> {
    return known && directory ? std::optional<EntryKind>(as) : std::nullopt;
  };
  switch (kind) {
    case EntryKind::kRun:
      if (name == "report.html" || IsRunFile(name)) return file(true);
      return subdirectory(name == "frames", EntryKind::kFrames);
    case EntryKind::kComparison:
    case EntryKind::kCase:
      if (name == "report.html" || name == "comparison.csv" || name == "comparison.json" ||
          name == "engines.json" || IsRunFigure(name) || EndsWith(name, ".mp4")) {
        return file(true);
      }
      // comparison_<backend>.{csv,json}: a third backend's and beyond.
      for (const char* extension : {".csv", ".json"}) {
        const std::string ext = extension;
        if (StartsWith(name, "comparison_") && EndsWith(name, ext) &&
            IsBackendName(name.substr(11, name.size() - 11 - ext.size()))) {
          return file(true);
        }
      }
      if (kind == EntryKind::kCase && (name == "row.csv" || name == "timing.csv")) {
        return file(true);
      }
      if (name == "frames") return subdirectory(true, EntryKind::kFrames);
      return subdirectory(IsBackendName(name), EntryKind::kRun);
    case EntryKind::kSweep:
      if (name == "sweep.yaml" || name == "results.csv" || name == "points.csv" ||
          name == "timings.csv" || name == "report.html" ||
          (StartsWith(name, "sweep_") && EndsWith(name, ".png"))) {
        return file(true);
      }
      if (name == "cases") return subdirectory(true, EntryKind::kCases);
      return subdirectory(name == "slurm", EntryKind::kSlurm);
    case EntryKind::kCases:
      return subdirectory(name.find_first_not_of("0123456789") == std::string::npos,
                          EntryKind::kCase);
    case EntryKind::kSlurm:
      return file(EndsWith(name, ".sbatch") || EndsWith(name, ".out"));
    case EntryKind::kFrames:
      return file(IsFrameName(name) || name == "timing.json" || EndsWith(name, ".mp4"));
    case EntryKind::kIdentification:
      return file(name == "identify.json" || name == "identify.csv" || name == "identify.png" ||
                  name == "identified.yaml");
    case EntryKind::kFile:
      break;
  }
  return std::nullopt;
}

EntryKind EntryKindOf(DirectoryKind kind) {
  switch (kind) {
    case DirectoryKind::kRun:
      return EntryKind::kRun;
    case DirectoryKind::kComparison:
      return EntryKind::kComparison;
    case DirectoryKind::kSweep:
      return EntryKind::kSweep;
    case DirectoryKind::kFrames:
      return EntryKind::kFrames;
    case DirectoryKind::kIdentification:
      return EntryKind::kIdentification;
  }
  return EntryKind::kRun;
}

// The first entry under `dir` (a directory of `kind`) that the project does not write there,
// or "".
std::string FirstForeignEntryOf(const fs::path& dir, EntryKind kind) {
  std::error_code error;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir, error)) {
    const std::string name = entry.path().filename().string();
    const bool directory = IsDirectoryEntry(entry);
    const std::optional<EntryKind> known = KnownEntry(kind, name, directory);
    if (!known) return entry.path().string();
    if (directory) {
      const std::string inside = FirstForeignEntryOf(entry.path(), *known);
      if (!inside.empty()) return inside;
    }
  }
  if (error) return dir.string() + " (cannot be listed: " + error.message() + ")";
  return "";
}

}  // namespace

// What a writer leaves for a moment: NAME.tmp.PID.N, a figure's NAME.tmp.png, report.html.tmp,
// the frames directory's write probe.
bool IsTemporaryName(const std::string& name) {
  return name.find(".tmp.") != std::string::npos || EndsWith(name, ".tmp") || name == ".write_test";
}

bool IsDirectoryEntry(const fs::directory_entry& entry) {
  std::error_code error;
  // A symbolic link is an entry of its own: removing it never touches what it points to.
  return entry.symlink_status(error).type() == fs::file_type::directory;
}

std::string FirstForeignEntry(const std::string& dir, DirectoryKind kind) {
  return FirstForeignEntryOf(dir, EntryKindOf(kind));
}

bool HoldsAnything(const std::string& dir, bool besides_lock) {
  std::error_code error;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir, error)) {
    if (besides_lock && entry.path().filename() == kLockName) continue;
    return true;
  }
  return false;
}

std::string AnyEntry(const std::string& dir) {
  std::error_code error;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir, error)) {
    if (entry.path().filename() != kLockName) return entry.path().string();
  }
  return dir;
}

}  // namespace formation
