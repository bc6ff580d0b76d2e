#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace followahead::server {

/// A change of several files of one folder made as one durable, atomic step: after a crash or a power loss
/// the folder holds the old files or the new ones, never a mix. How (a write-ahead record):
///   1. every new file is written under a temporary name in the folder and fsynced;
///   2. a commit record naming each rename and removal is written, fsynced and renamed into place, and the
///      folder fsynced: the commit point;
///   3. the renames and removals are made (inside `guard`, where the caller keeps its readers off), and the
///      folder is fsynced again; the record is removed.
/// A crash before 2 leaves the old files; recoverFolder() deletes the temporaries. A crash after 2 leaves the
/// record; recoverFolder() finishes the renames and removals (each is idempotent). Temporaries and records
/// are hidden files named ".fa-<tag>-<random>...". One commit at a time per folder; not thread-safe.
class FolderCommit {
 public:
  /// `tag` names the temporaries (a map id); it must be a plain file-name part.
  FolderCommit(std::filesystem::path folder, const std::string& tag);
  /// An uncommitted change removes its temporaries.
  ~FolderCommit();
  FolderCommit(const FolderCommit&) = delete;
  FolderCommit& operator=(const FolderCommit&) = delete;

  /// `bytes` become the folder's file `name`. Written and fsynced now. Throws std::system_error.
  void write(const std::string& name, const std::string& bytes);
  /// The existing file `file` (on the same file system) becomes `name`: moved to a temporary now, fsynced.
  void adopt(const std::string& name, const std::filesystem::path& file);
  /// The folder's file `name` goes (if it exists then).
  void remove(const std::string& name);

  /// Steps 2 and 3. `guard` is called once with the function that changes the visible files. Throws
  /// std::system_error; before the commit point nothing visible has changed.
  void commit(const std::function<void(const std::function<void()>&)>& guard);

  /// A scratch directory in the folder (same file system, removed with the temporaries), e.g. for a writer
  /// that produces files by name.
  std::filesystem::path scratch();

 private:
  std::filesystem::path temporary(const std::string& name) const;

  std::filesystem::path folder_;
  std::string prefix_;                                        ///< ".fa-<tag>-<random>"
  std::vector<std::pair<std::string, std::string>> renames_;  ///< temporary -> final name
  std::vector<std::string> removes_;
  bool committed_ = false;
};

/// At start, before anything reads the folder: finishes every committed change, then deletes the temporaries
/// of uncommitted ones (and the leftovers of fa-server 0.1's uploads). Returns what it did, for the log.
std::vector<std::string> recoverFolder(const std::filesystem::path& folder);

/// fsync of a file's data, or of a folder's entries. Throw std::system_error.
void fsyncPath(const std::filesystem::path& path, bool directory);

}  // namespace followahead::server
