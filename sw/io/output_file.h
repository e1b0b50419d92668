// Writing output files so that a reader never sees half of one: the one way every kpaccel
// command writes its results (detect YAML, camera file, map, depth outputs, trajectories,
// overlays).
//
// An OutputFile is created at a unique temporary name in the folder of its target
// (".NAME.tmp-PID-N": dot-prefixed, so that `*.yml`, `*.csv` or `*.png` globs never pick it up,
// and unique to the process and the file, so that two runs writing the same output never share
// a temporary). Every write and the close are checked; Close() fsyncs the file; Commit() renames
// it over the target and fsyncs the folder. Until then the target is untouched: a failed write
// (ENOSPC, EIO), an exception or an interrupt leaves the previous file as it was, byte for byte.
// Errors are std::runtime_error, one line naming the target: "out.yml: cannot write (No space
// left on device)".
//
// Several files that belong together (depth's CSV, PLY, PNG and JSON; a trajectory and its
// overlay frames) go into one OutputSet and are committed together: every file is written and
// fsynced at its temporary name first, and only when all are complete are they renamed, one
// after the other, with SIGINT, SIGTERM and SIGHUP held back until the last rename and an
// exclusive flock on the folder, so that two runs committing into one folder rename their sets
// one after the other. So a failure, an interrupt or a second run gives all of the old files or
// all of the new ones; a rename failing half-way puts back the earlier files, kept under a hard
// link until the last rename. Only a crash of the machine or SIGKILL in the microseconds
// between two renames can leave some files new and some old (and a hidden ".NAME.tmp-*" file); that
// window is accepted because closing it would need the whole output folder swapped, and the folders
// also hold files kpaccel does not own (frames, other runs).
//
// Temporary files are removed on every error path (destructors) and on SIGINT, SIGTERM and
// SIGHUP: a signal handler, installed with the first output file unless the signal is ignored,
// unlinks the registered temporaries (names prepared in advance; only unlink, ftruncate, fsync
// and rename, which are async-signal-safe) and re-raises the signal. A file that grows row by row
// (depth --video's pairs.csv, localize's trajectory) can instead be kept on a signal: after
// KeepOnSignal() the handler cuts it to the rows completed so far and renames it over the
// target, so an interrupted run keeps a file that is complete up to its last row.
//
// For tests, the environment variable KPACCEL_FAIL_OUTPUT=OP:N (OP one of write, fsync, rename;
// N counted from 1 over the whole process) makes the N-th such call fail as a full disk (write:
// ENOSPC) or a failing disk (fsync, rename: EIO) would, so that every command's failure path
// can be run without filling a disk.
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace kpa::io {

class OutputFile {
 public:
  // Creates the temporary beside `path` (its folder must exist). `suffix` is appended to the
  // temporary's name, for writers that pick a format from the name (".avi").
  explicit OutputFile(const std::string& path, const std::string& suffix = "");
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;
  // Removes the temporary unless the file was committed.
  ~OutputFile();

  // Appends `n` bytes; throws (naming the target) when not all of them could be written.
  void Write(const void* data, size_t n);
  void Write(std::string_view bytes) { Write(bytes.data(), bytes.size()); }
  // Marks what has been written so far as complete rows: on SIGINT, SIGTERM or SIGHUP the file
  // is cut to this length and renamed over the target instead of being removed. Call it after
  // each complete row.
  void KeepOnSignal();
  // fsync and close, both checked (idempotent).
  void Close();
  // Close, rename over the target, fsync the folder.
  void Commit();

  const std::string& path() const { return path_; }
  const std::string& temporary() const { return temporary_; }
  bool committed() const { return committed_; }

 private:
  friend class OutputSet;
  void Rename();
  [[noreturn]] void Fail(const std::string& what, int error);

  std::string path_, temporary_;
  int fd_ = -1;
  long long length_ = 0;
  bool committed_ = false;
  struct Entry* entry_ = nullptr;  // the signal handler's view of this file
};

// Files committed as one set (see the top of this file).
class OutputSet {
 public:
  OutputSet() = default;
  OutputSet(const OutputSet&) = delete;
  OutputSet& operator=(const OutputSet&) = delete;
  // Removes the temporaries of an uncommitted set, and the folders CreateFolder made if they are
  // empty again.
  ~OutputSet();

  // Creates `dir` (and its parents) if missing; an uncommitted set removes what it created.
  void CreateFolder(const std::string& dir);
  // A new file of the set, written by the caller.
  OutputFile& Add(const std::string& path, const std::string& suffix = "");
  // A new file holding `bytes`, written and closed at once.
  void Put(const std::string& path, std::string_view bytes);
  // Closes every file (fsync), then renames them all and fsyncs their folders. A failure
  // before the first rename leaves every target as it was.
  void Commit();
  // Commit, but only when none of the targets exists (nothing is replaced); else removes the
  // temporaries and returns false.
  bool CommitIfNoneExists();
  size_t size() const { return files_.size(); }

 private:
  std::vector<std::string> Folders() const;

  std::vector<std::unique_ptr<OutputFile>> files_;
  std::vector<std::string> created_;
  bool committed_ = false;
};

// `bytes` written to `path` through an OutputFile and committed.
void WriteOutputFile(const std::string& path, std::string_view bytes);

// Sets the fault to inject, as KPACCEL_FAIL_OUTPUT would ("write:3"; "" for none), and resets
// the counts. For tests.
void SetOutputFault(const std::string& spec);

}  // namespace kpa::io
