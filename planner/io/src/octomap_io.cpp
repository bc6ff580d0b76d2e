#include "followahead/io/octomap_io.hpp"

#include <fstream>
#include <sstream>
#include <system_error>

#include <octomap/AbstractOcTree.h>
#include <octomap/OcTree.h>

namespace followahead::io {
namespace {

// OcTree::readBinary(istream) checks the "# Octomap OcTree binary file" header and the tree id, then reads
// the nodes; a stream that runs dry part-way is caught by the stream state. Throws MapLoadError.
std::shared_ptr<octomap::OcTree> readBinaryStream(std::istream& in, const std::string& source) {
  auto tree = std::make_shared<octomap::OcTree>(0.1);  // the file's resolution replaces this
  bool ok = false;
  try {
    ok = tree->readBinary(in);
  } catch (const std::exception& e) {
    throw MapLoadError(source + ": not a readable OctoMap binary tree: " + e.what());
  }
  if (!ok || in.bad() || (in.fail() && !in.eof())) {
    throw MapLoadError(source + ": not a readable OctoMap binary (.bt) OcTree");
  }
  if (tree->size() == 0) {
    throw MapLoadError(source + ": the OctoMap tree is empty");
  }
  return tree;
}

}  // namespace

std::shared_ptr<octomap::OcTree> readOcTree(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw MapLoadError(path.string() + ": no such file");
  }
  const std::string ext = path.extension().string();
  if (ext == ".bt") {
    std::ifstream in(path, std::ios::binary);
    if (!in) {
      throw MapLoadError(path.string() + ": cannot open the file");
    }
    return readBinaryStream(in, path.string());
  }
  if (ext == ".ot") {
    std::ifstream in(path, std::ios::binary);
    if (!in) {
      throw MapLoadError(path.string() + ": cannot open the file");
    }
    std::unique_ptr<octomap::AbstractOcTree> any;
    try {
      any.reset(octomap::AbstractOcTree::read(in));
    } catch (const std::exception& e) {
      throw MapLoadError(path.string() + ": not a readable OctoMap (.ot) file: " + e.what());
    }
    if (!any) {
      throw MapLoadError(path.string() + ": not a readable OctoMap (.ot) file");
    }
    auto* tree = dynamic_cast<octomap::OcTree*>(any.get());
    if (tree == nullptr) {
      throw MapLoadError(path.string() + ": the .ot file holds a " + any->getTreeType() + ", not an OcTree");
    }
    any.release();
    if (tree->size() == 0) {
      delete tree;
      throw MapLoadError(path.string() + ": the OctoMap tree is empty");
    }
    return std::shared_ptr<octomap::OcTree>(tree);
  }
  throw MapLoadError(path.string() + ": unknown OctoMap file type '" + ext + "' (need .bt or .ot)");
}

std::shared_ptr<octomap::OcTree> readOcTreeBinary(const std::string& bytes) {
  std::istringstream in(bytes, std::ios::in | std::ios::binary);
  return readBinaryStream(in, "OctoMap upload");
}

}  // namespace followahead::io
