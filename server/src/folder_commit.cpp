#include "folder_commit.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <fstream>
#include <random>
#include <sstream>
#include <system_error>

namespace fs = std::filesystem;

namespace followahead::server {
namespace {

constexpr const char* kRecordHeader = "followahead folder commit 1";

[[noreturn]] void fail(const std::string& what, const fs::path& path) {
  throw std::system_error(errno, std::generic_category(), what + " " + path.string());
}

std::string randomHex() {
  thread_local std::mt19937_64 gen{std::random_device{}()};
  std::ostringstream s;
  s << std::hex << gen();
  return s.str();
}

void writeFile(const fs::path& path, const std::string& bytes) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) fail("cannot create", path);
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int e = errno;
      ::close(fd);
      errno = e;
      fail("cannot write", path);
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0) {
    const int e = errno;
    ::close(fd);
    errno = e;
    fail("cannot fsync", path);
  }
  if (::close(fd) != 0) fail("cannot close", path);
}

void renameFile(const fs::path& from, const fs::path& to) {
  if (::rename(from.c_str(), to.c_str()) != 0) fail("cannot rename " + from.string() + " to", to);
}

void unlinkIfThere(const fs::path& path) {
  if (::unlink(path.c_str()) != 0 && errno != ENOENT) fail("cannot remove", path);
}

struct Record {
  std::vector<std::pair<std::string, std::string>> renames;
  std::vector<std::string> removes;
};

std::string recordText(const Record& r) {
  std::string text = std::string(kRecordHeader) + "\n";
  for (const auto& [from, to] : r.renames) text += "rename\t" + from + "\t" + to + "\n";
  for (const auto& name : r.removes) text += "remove\t" + name + "\n";
  return text + "end\n";
}

// A record that is not complete (no "end") was never committed: it cannot exist as the renamed record, since
// the record is fsynced before its rename, but a foreign file of that name is left alone.
bool parseRecord(const fs::path& path, Record& out) {
  std::ifstream in(path);
  std::string line;
  if (!std::getline(in, line) || line != kRecordHeader) return false;
  while (std::getline(in, line)) {
    if (line == "end") return true;
    std::istringstream fields(line);
    std::string verb, a, b;
    std::getline(fields, verb, '\t');
    std::getline(fields, a, '\t');
    std::getline(fields, b, '\t');
    if (verb == "rename" && !a.empty() && !b.empty()) {
      out.renames.emplace_back(a, b);
    } else if (verb == "remove" && !a.empty()) {
      out.removes.push_back(a);
    } else {
      return false;
    }
  }
  return false;
}

// Idempotent: a rename whose temporary is gone was made already.
void apply(const fs::path& folder, const Record& r) {
  for (const auto& [from, to] : r.renames) {
    if (fs::exists(folder / from)) renameFile(folder / from, folder / to);
  }
  for (const auto& name : r.removes) unlinkIfThere(folder / name);
}

}  // namespace

void fsyncPath(const fs::path& path, bool directory) {
  const int fd = ::open(path.c_str(), (directory ? O_DIRECTORY : 0) | O_RDONLY | O_CLOEXEC);
  if (fd < 0) fail("cannot open", path);
  if (::fsync(fd) != 0) {
    const int e = errno;
    ::close(fd);
    errno = e;
    fail("cannot fsync", path);
  }
  ::close(fd);
}

FolderCommit::FolderCommit(fs::path folder, const std::string& tag)
    : folder_(std::move(folder)), prefix_(".fa-" + tag + "-" + randomHex()) {}

FolderCommit::~FolderCommit() {
  if (committed_) return;
  std::error_code ec;
  for (const auto& [from, to] : renames_) fs::remove(folder_ / from, ec);
  fs::remove_all(folder_ / (prefix_ + ".scratch"), ec);
}

fs::path FolderCommit::temporary(const std::string& name) const { return folder_ / (prefix_ + "." + name); }

fs::path FolderCommit::scratch() {
  const fs::path dir = folder_ / (prefix_ + ".scratch");
  fs::create_directories(dir);
  return dir;
}

void FolderCommit::write(const std::string& name, const std::string& bytes) {
  const fs::path tmp = temporary(name);
  renames_.emplace_back(tmp.filename().string(), name);  // first: a failed write is still cleaned up
  writeFile(tmp, bytes);
}

void FolderCommit::adopt(const std::string& name, const fs::path& file) {
  const fs::path tmp = temporary(name);
  renameFile(file, tmp);
  renames_.emplace_back(tmp.filename().string(), name);
  fsyncPath(tmp, false);
}

void FolderCommit::remove(const std::string& name) { removes_.push_back(name); }

void FolderCommit::commit(const std::function<void(const std::function<void()>&)>& guard) {
  const Record record{renames_, removes_};
  const fs::path record_tmp = folder_ / (prefix_ + ".commit.tmp");
  const fs::path record_path = folder_ / (prefix_ + ".commit");
  writeFile(record_tmp, recordText(record));
  renameFile(record_tmp, record_path);
  fsyncPath(folder_, true);  // the commit point
  committed_ = true;
  guard([&] { apply(folder_, record); });
  fsyncPath(folder_, true);  // the new files are durable: now the caller may answer
  std::error_code ec;
  fs::remove(record_path, ec);  // a record that outlives a crash is replayed as a no-op
  fs::remove_all(folder_ / (prefix_ + ".scratch"), ec);
}

std::vector<std::string> recoverFolder(const fs::path& folder) {
  std::vector<std::string> done;
  std::error_code ec;
  std::vector<fs::path> records, leftovers;
  for (const auto& entry : fs::directory_iterator(folder, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(".fa-", 0) == 0) {
      if (name.size() > 7 && name.compare(name.size() - 7, 7, ".commit") == 0) {
        records.push_back(entry.path());
      } else {
        leftovers.push_back(entry.path());
      }
    } else if (name.rfind(".upload-", 0) == 0 ||
               (name[0] == '.' && name.find(".tmp-") != std::string::npos)) {
      leftovers.push_back(entry.path());  // fa-server 0.1's staging folders and temporaries
    }
  }
  for (const auto& path : records) {
    Record r;
    if (!parseRecord(path, r)) continue;
    apply(folder, r);
    fsyncPath(folder, true);
    fs::remove(path, ec);
    done.push_back("finished the committed change " + path.filename().string());
  }
  for (const auto& path : leftovers) {
    if (!fs::exists(path, ec)) continue;  // renamed by a record above
    fs::remove_all(path, ec);
    done.push_back("removed " + path.filename().string() + " (an upload that never committed)");
  }
  return done;
}

}  // namespace followahead::server
