#pragma once

#include <filesystem>
#include <memory>
#include <string>

#include "followahead/io/map_io.hpp"
#include "followahead/octomap_world.hpp"

namespace octomap {
class OcTree;
}

namespace followahead::io {

/// Reads a `.bt` (binary) or `.ot` (full) OctoMap file. Throws MapLoadError on anything but an OcTree.
std::shared_ptr<octomap::OcTree> readOcTree(const std::filesystem::path& path);
/// Reads an OctoMap `.bt` stream from memory (an upload body). Throws MapLoadError.
std::shared_ptr<octomap::OcTree> readOcTreeBinary(const std::string& bytes);

}  // namespace followahead::io
