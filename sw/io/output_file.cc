// OutputFile and OutputSet (output_file.h): unique temporaries, checked writes, fsync, rename,
// and the signal handler that removes (or keeps, cut to their complete rows) the temporaries of
// an interrupted run.
#include "sw/io/output_file.h"

#include <fcntl.h>
#include <pthread.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <stdexcept>
#include <system_error>

namespace kpa::io {

// What the signal handler knows of one temporary. Strings are set before the entry is
// registered and never change; the handler only reads them.
struct Entry {
  std::string temporary, path;
  std::atomic<int> fd{-1};
  std::atomic<long long> keep_length{-1};  // >= 0: on a signal, cut to this and commit
};

namespace {

constexpr int kSignals[] = {SIGINT, SIGTERM, SIGHUP};

// The registered temporaries. Changed only under Guard (the signals blocked in this thread,
// then the spin lock), so that the handler, which takes the same lock, never sees a change half
// made: in this thread it cannot run while the lock is held, in another it waits for it.
std::vector<Entry*>* registry = nullptr;
std::atomic_flag registry_lock = ATOMIC_FLAG_INIT;

class Guard {
 public:
  Guard() {
    sigset_t s;
    sigemptyset(&s);
    for (int sig : kSignals) sigaddset(&s, sig);
    pthread_sigmask(SIG_BLOCK, &s, &old_);
    while (registry_lock.test_and_set(std::memory_order_acquire)) {
    }
  }
  ~Guard() {
    registry_lock.clear(std::memory_order_release);
    pthread_sigmask(SIG_SETMASK, &old_, nullptr);
  }
  Guard(const Guard&) = delete;
  Guard& operator=(const Guard&) = delete;

 private:
  sigset_t old_;
};

void OnSignal(int sig) {
  const int saved = errno;
  while (registry_lock.test_and_set(std::memory_order_acquire)) {
  }
  if (registry) {
    for (Entry* e : *registry) {
      const long long keep = e->keep_length.load();
      if (keep >= 0) {
        const int fd = e->fd.load();
        if (fd >= 0) {
          (void)::ftruncate(fd, static_cast<off_t>(keep));
          (void)::fsync(fd);
        }
        if (::rename(e->temporary.c_str(), e->path.c_str()) == 0) continue;
      }
      (void)::unlink(e->temporary.c_str());
    }
  }
  // The lock stays taken: the process ends with the signal re-raised below.
  struct sigaction dfl;
  std::memset(&dfl, 0, sizeof dfl);
  dfl.sa_handler = SIG_DFL;
  sigemptyset(&dfl.sa_mask);
  sigaction(sig, &dfl, nullptr);
  raise(sig);  // delivered when the handler returns (the signal is blocked while it runs)
  errno = saved;
}

void InstallHandler() {
  static std::once_flag once;
  std::call_once(once, [] {
    registry = new std::vector<Entry*>;
    for (int sig : kSignals) {
      struct sigaction old;
      if (sigaction(sig, nullptr, &old) != 0) continue;
      if ((old.sa_flags & SA_SIGINFO) || old.sa_handler != SIG_DFL) continue;  // keep theirs
      struct sigaction sa;
      std::memset(&sa, 0, sizeof sa);
      sa.sa_handler = OnSignal;
      sigemptyset(&sa.sa_mask);
      for (int s : kSignals) sigaddset(&sa.sa_mask, s);
      sigaction(sig, &sa, nullptr);
    }
  });
}

// Removes `e` from the registry and frees it; call under Guard.
void Unregister(Entry* e) {
  registry->erase(std::remove(registry->begin(), registry->end(), e), registry->end());
  delete e;
}

// Fault injection (KPACCEL_FAIL_OUTPUT=OP:N).
struct Fault {
  std::string op;
  long n = 0;
  long count[3] = {0, 0, 0};  // write, fsync, rename
};

Fault& TheFault() {
  static Fault f = [] {
    Fault g;
    const char* env = std::getenv("KPACCEL_FAIL_OUTPUT");
    if (env) {
      const std::string s(env);
      const size_t colon = s.find(':');
      if (colon != std::string::npos) {
        g.op = s.substr(0, colon);
        g.n = std::strtol(s.c_str() + colon + 1, nullptr, 10);
      }
    }
    return g;
  }();
  return f;
}

// True when this call of `op` is to fail.
bool Injected(int which, const char* op) {
  Fault& f = TheFault();
  ++f.count[which];
  return f.n > 0 && f.op == op && f.count[which] == f.n;
}

std::string Folder(const std::string& path) {
  const std::filesystem::path p = std::filesystem::path(path).parent_path();
  return p.empty() ? std::string(".") : p.string();
}

void SyncFolder(const std::string& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;
  // Best effort: the renames are done; some file systems refuse fsync on a folder (EINVAL).
  (void)::fsync(fd);
  ::close(fd);
}

// An exclusive flock on each folder while a set is renamed, so that two processes committing sets
// into one folder rename theirs one set after the other, never interleaved.
class FolderLocks {
 public:
  explicit FolderLocks(std::vector<std::string> folders) {
    std::sort(folders.begin(), folders.end());  // one order: no deadlock between two sets
    folders.erase(std::unique(folders.begin(), folders.end()), folders.end());
    for (const std::string& d : folders) {
      const int fd = ::open(d.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
      if (fd < 0) continue;  // the renames report what is wrong
      while (::flock(fd, LOCK_EX) != 0 && errno == EINTR) {
      }
      fds_.push_back(fd);
    }
  }
  ~FolderLocks() {
    for (int fd : fds_) ::close(fd);  // closing releases the lock
  }
  FolderLocks(const FolderLocks&) = delete;
  FolderLocks& operator=(const FolderLocks&) = delete;

 private:
  std::vector<int> fds_;
};

std::string Message(const std::string& path, const std::string& what, int error) {
  return path + ": cannot write (" + (what.empty() ? "" : what + ": ") + std::strerror(error) + ")";
}

}  // namespace

OutputFile::OutputFile(const std::string& path, const std::string& suffix) : path_(path) {
  InstallHandler();
  static std::atomic<unsigned> counter{0};
  std::string name = std::filesystem::path(path).filename().string();
  if (name.size() > 200) name.resize(200);  // room for the tag within NAME_MAX
  const std::filesystem::path folder = std::filesystem::path(path).parent_path();
  for (int attempt = 0; attempt < 100; ++attempt) {
    const std::string tag = "." + name + ".tmp-" + std::to_string(::getpid()) + "-" +
                            std::to_string(counter.fetch_add(1)) + suffix;
    const std::string temporary = (folder / tag).string();
    auto* e = new Entry;
    e->temporary = temporary;
    e->path = path;
    int fd;
    {
      Guard g;
      fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
      if (fd >= 0) {
        e->fd = fd;
        registry->push_back(e);
      }
    }
    if (fd >= 0) {
      temporary_ = temporary;
      fd_ = fd;
      entry_ = e;
      return;
    }
    const int error = errno;
    delete e;
    if (error != EEXIST) throw std::runtime_error(Message(path, "", error));
  }
  throw std::runtime_error(Message(path, "no free temporary name", EEXIST));
}

OutputFile::~OutputFile() {
  if (committed_ || entry_ == nullptr) return;
  Guard g;
  entry_->fd = -1;
  if (fd_ >= 0) ::close(fd_);
  ::unlink(temporary_.c_str());
  Unregister(entry_);
}

void OutputFile::Fail(const std::string& what, int error) {
  throw std::runtime_error(Message(path_, what, error));
}

void OutputFile::Write(const void* data, size_t n) {
  if (fd_ < 0) Fail("written after close", EBADF);
  // A file kept on a signal is written under the lock, so that the handler never cuts it
  // while a row is half written.
  const bool keep = entry_->keep_length.load() >= 0;
  std::unique_ptr<Guard> g;
  if (keep) g = std::make_unique<Guard>();
  const char* p = static_cast<const char*>(data);
  while (n > 0) {
    ssize_t w;
    if (Injected(0, "write")) {
      w = -1;
      errno = ENOSPC;
    } else {
      w = ::write(fd_, p, std::min<size_t>(n, 1 << 30));
    }
    if (w < 0) {
      if (errno == EINTR) continue;
      Fail("", errno);
    }
    if (w == 0) Fail("", EIO);
    p += w;
    n -= size_t(w);
    length_ += w;
  }
}

void OutputFile::KeepOnSignal() {
  entry_->keep_length = length_;
}

void OutputFile::Close() {
  if (fd_ < 0) return;
  const int fd = fd_;
  {
    Guard g;
    entry_->fd = -1;
    fd_ = -1;
  }
  int error = 0;
  if (Injected(1, "fsync"))
    error = EIO;
  else if (::fsync(fd) != 0)
    error = errno;
  if (::close(fd) != 0 && error == 0 && errno != EINTR) error = errno;
  if (error != 0) Fail("", error);
}

void OutputFile::Rename() {
  int error = 0;
  if (Injected(2, "rename"))
    error = EIO;
  else if (::rename(temporary_.c_str(), path_.c_str()) != 0)
    error = errno;
  if (error != 0) Fail("", error);
  committed_ = true;
  Unregister(entry_);
  entry_ = nullptr;
}

void OutputFile::Commit() {
  Close();
  {
    Guard g;
    Rename();
  }
  SyncFolder(Folder(path_));
}

OutputSet::~OutputSet() {
  files_.clear();  // removes the temporaries of uncommitted files
  if (committed_) return;
  for (auto it = created_.rbegin(); it != created_.rend(); ++it) ::rmdir(it->c_str());
}

void OutputSet::CreateFolder(const std::string& dir) {
  std::vector<std::string> missing;
  std::error_code ec;
  for (std::filesystem::path p = dir; !p.empty() && !std::filesystem::exists(p, ec);
       p = p.parent_path()) {
    missing.push_back(p.string());
    if (p == p.parent_path()) break;
  }
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir))
    throw std::runtime_error(dir + ": cannot create the folder (" +
                             (ec ? ec.message() : std::string("not a folder")) + ")");
  created_.insert(created_.end(), missing.rbegin(), missing.rend());
}

OutputFile& OutputSet::Add(const std::string& path, const std::string& suffix) {
  files_.push_back(std::make_unique<OutputFile>(path, suffix));
  return *files_.back();
}

void OutputSet::Put(const std::string& path, std::string_view bytes) {
  OutputFile& f = Add(path);
  f.Write(bytes);
  f.Close();
}

std::vector<std::string> OutputSet::Folders() const {
  std::vector<std::string> folders;
  for (auto& f : files_) folders.push_back(Folder(f->path()));
  std::sort(folders.begin(), folders.end());
  folders.erase(std::unique(folders.begin(), folders.end()), folders.end());
  return folders;
}

void OutputSet::Commit() {
  for (auto& f : files_) f->Close();
  const std::vector<std::string> folders = Folders();
  {
    FolderLocks locks(folders);
    Guard g;  // no interrupt between the first rename and the last
    // Each earlier file is kept under a second name (a hard link) until every rename is done,
    // so that a rename failing half-way through the set puts the earlier files back.
    std::vector<std::string> backups(files_.size());
    for (size_t i = 0; i < files_.size(); ++i) {
      const std::string b = files_[i]->temporary() + ".old";
      if (::link(files_[i]->path().c_str(), b.c_str()) == 0) backups[i] = b;
    }
    size_t done = 0;
    try {
      for (; done < files_.size(); ++done) files_[done]->Rename();
    } catch (...) {
      for (size_t i = 0; i < done; ++i) {
        if (!backups[i].empty())
          ::rename(backups[i].c_str(), files_[i]->path().c_str());
        else
          ::unlink(files_[i]->path().c_str());
      }
      for (const std::string& b : backups)
        if (!b.empty()) ::unlink(b.c_str());
      throw;
    }
    for (const std::string& b : backups)
      if (!b.empty()) ::unlink(b.c_str());
  }
  for (const std::string& d : folders) SyncFolder(d);
  committed_ = true;
}

bool OutputSet::CommitIfNoneExists() {
  for (auto& f : files_) f->Close();
  const std::vector<std::string> folders = Folders();
  {
    FolderLocks locks(folders);
    struct stat st;
    for (auto& f : files_)
      if (::lstat(f->path().c_str(), &st) == 0) return false;
    Guard g;
    size_t placed = 0;
    for (; placed < files_.size(); ++placed) {
      OutputFile& f = *files_[placed];
      if (::renameat2(AT_FDCWD, f.temporary().c_str(), AT_FDCWD, f.path().c_str(),
                      RENAME_NOREPLACE) == 0) {
        f.committed_ = true;
        Unregister(f.entry_);
        f.entry_ = nullptr;
        continue;
      }
      if (errno == EEXIST) break;
      if (errno == EINVAL || errno == ENOSYS) {  // no RENAME_NOREPLACE here: checked above
        f.Rename();
        continue;
      }
      f.Fail("", errno);
    }
    if (placed < files_.size()) {  // another run wrote one of them meanwhile: take ours back
      for (size_t i = 0; i < placed; ++i) ::unlink(files_[i]->path().c_str());
      return false;
    }
  }
  for (const std::string& d : folders) SyncFolder(d);
  committed_ = true;
  return true;
}

void WriteOutputFile(const std::string& path, std::string_view bytes) {
  OutputFile f(path);
  f.Write(bytes);
  f.Commit();
}

void SetOutputFault(const std::string& spec) {
  Fault& f = TheFault();
  f = Fault();
  const size_t colon = spec.find(':');
  if (colon == std::string::npos) return;
  f.op = spec.substr(0, colon);
  f.n = std::strtol(spec.c_str() + colon + 1, nullptr, 10);
}

}  // namespace kpa::io
