#include "followahead/io/octomap_io.hpp"

#include <cmath>
#include <fstream>
#include <sstream>
#include <system_error>
#include <vector>

#include <octomap/AbstractOcTree.h>
#include <octomap/OcTree.h>

namespace followahead::io {
namespace {

// OcTree::readBinaryNode recurses once per level of the stream with no depth limit, so a crafted stream of
// "inner node" codes (2 bytes a level) overflows the reading thread's stack: a 4 MB upload is 2 million
// levels. This walks the node codes first, iteratively, and refuses anything OctoMap could not have written:
// more than the 16 levels of an OcTree, a stream that ends inside the tree, a resolution that is not a
// positive finite number. The header is tokenised exactly as OctoMap's AbstractOcTree::readHeader does.
void checkBinaryStream(const std::string& bytes, const std::string& source) {
  std::istringstream in(bytes, std::ios::in | std::ios::binary);
  std::string line;
  std::getline(in, line);  // the "# Octomap OcTree binary file" line; OctoMap checks it
  std::string token;
  double res = 0.0;
  bool have_res = false;
  while (in.good()) {
    in >> token;
    if (token == "data") {
      char c;
      do {
        c = static_cast<char>(in.get());
      } while (in.good() && c != '\n');
      break;
    }
    if (token == "res") {
      in >> res;
      have_res = true;
    } else if (token == "id" || token == "size") {
      std::string value;
      in >> value;
    } else {
      char c;
      do {
        c = static_cast<char>(in.get());
      } while (in.good() && c != '\n');
    }
  }
  if (!in.good()) return;  // no data section: OctoMap itself refuses the header
  if (have_res && !(std::isfinite(res) && res > 0.0)) {
    throw MapLoadError(source + ": the OctoMap resolution must be a positive number");
  }
  constexpr std::size_t kTreeDepth = 16;  // octomap::OcTreeBaseImpl's tree_depth
  std::size_t pos = static_cast<std::size_t>(in.tellg());
  // pending[d]: inner children of the node at depth d not yet read (they follow depth first).
  std::vector<int> pending;
  auto readNode = [&] {
    if (pending.size() >= kTreeDepth) {
      throw MapLoadError(source + ": the OctoMap tree is deeper than " + std::to_string(kTreeDepth) +
                         " levels");
    }
    if (pos + 2 > bytes.size()) {
      throw MapLoadError(source + ": the OctoMap stream ends inside the tree");
    }
    int inner = 0;
    for (int b = 0; b < 2; ++b) {
      const auto code = static_cast<unsigned char>(bytes[pos + static_cast<std::size_t>(b)]);
      for (int child = 0; child < 4; ++child) {
        inner += ((code >> (2 * child)) & 3u) == 3u ? 1 : 0;
      }
    }
    pos += 2;
    pending.push_back(inner);
  };
  readNode();
  while (!pending.empty()) {
    if (pending.back() == 0) {
      pending.pop_back();
      continue;
    }
    --pending.back();
    readNode();
  }
}

// OcTree::readBinary(istream) checks the "# Octomap OcTree binary file" header and the tree id, then reads
// the nodes; a stream that runs dry part-way is caught by the stream state. Throws MapLoadError.
std::shared_ptr<octomap::OcTree> readBinaryStream(std::istream& in, const std::string& source) {
  {
    std::ostringstream all;
    all << in.rdbuf();
    checkBinaryStream(all.str(), source);
    in.clear();
    in.seekg(0);
  }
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
