// Writing files so that an interrupted or failed write leaves nothing behind:
// every output is written under a temporary name beside its destination and
// renamed into place only when complete.
#pragma once

#include <filesystem>
#include <string>

namespace turf {

// A temporary sibling name for `dest` ("dest.tmp-PID-N"), unique per call.
std::filesystem::path temporarySibling(const std::filesystem::path& dest);

// Renames `tmp` onto `dest`, replacing a file or a whole folder atomically
// where the file system allows (a folder is swapped through a second name).
void commitPath(const std::filesystem::path& tmp, const std::filesystem::path& dest);

std::string readFileBytes(const std::filesystem::path& p);
void writeFileAtomic(const std::filesystem::path& dest, const std::string& bytes);

// XXH64 of some bytes, as 16 hex digits (the asset's checksums).
std::string checksumHex(const void* data, std::size_t size);

}  // namespace turf
