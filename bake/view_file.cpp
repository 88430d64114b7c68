#include "bake/view_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "base/error.h"
#include "base/files.h"

namespace turf {

namespace fs = std::filesystem;

namespace {

const char kMagic[8] = {'t', 'u', 'r', 'f', 'v', 'i', 'e', 'w'};
constexpr std::size_t kSumSize = 16;  // hex digits of XXH64

// magic | config checksum | view | (count, floats) x 3 | checksum
constexpr std::size_t kRgbOffset = 8 + kSumSize + 8 + 8;

std::size_t fileSize(int lights, int texels) {
    const std::size_t rgb = std::size_t(lights) * texels * 3, depth = texels, sky = std::size_t(texels) * 3;
    return kRgbOffset + rgb * 4 + 8 + depth * 4 + 8 + sky * 4 + kSumSize;
}

}  // namespace

std::string viewFileName(int view) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "view_%04d.bin", view);
    return buf;
}

std::string writeViewFile(const fs::path& path, const std::string& configSum, int view,
                          const ViewImages& img) {
    TURF_CHECK(configSum.size() == kSumSize, "config checksum of the wrong size");
    std::string bytes(kMagic, 8);
    bytes += configSum;
    const std::uint64_t v = std::uint64_t(view);
    bytes.append(reinterpret_cast<const char*>(&v), 8);
    auto append = [&](const std::vector<float>& f) {
        std::uint64_t n = f.size();
        bytes.append(reinterpret_cast<const char*>(&n), 8);
        bytes.append(reinterpret_cast<const char*>(f.data()), f.size() * sizeof(float));
    };
    append(img.rgb);
    append(img.depth);
    append(img.sky);
    const std::string sum = checksumHex(bytes.data(), bytes.size());
    bytes += sum;
    writeFileAtomic(path, bytes);
    return sum;
}

std::string readViewFile(const fs::path& path, const std::string& configSum, int view, int lights, int texels,
                         ViewImages& img, std::string* checksum) {
    std::error_code ec;
    if (!fs::is_regular_file(path, ec)) return "missing";
    // The size first: a file of the wrong size is never read.
    const std::size_t want = fileSize(lights, texels), size = std::size_t(fs::file_size(path, ec));
    if (ec || size != want)
        return "is " + std::to_string(size) + " bytes, a view of this bake has " + std::to_string(want);
    const std::string b = readFileBytes(path);
    if (b.size() != want) return "changed while it was read";
    if (std::memcmp(b.data(), kMagic, 8) != 0) return "is not a turf view file (bad magic)";
    if (checksumHex(b.data(), b.size() - kSumSize) != b.substr(b.size() - kSumSize))
        return "its checksum does not match (truncated or changed)";
    if (b.compare(8, kSumSize, configSum) != 0) return "belongs to another bake (config checksum differs)";
    std::uint64_t stored;
    std::memcpy(&stored, b.data() + 8 + kSumSize, 8);
    if (stored != std::uint64_t(view))
        return "holds view " + std::to_string(stored) + ", not " + std::to_string(view);
    std::size_t off = 8 + kSumSize + 8;
    auto take = [&](std::vector<float>& f, std::size_t n) {
        std::uint64_t count;
        std::memcpy(&count, b.data() + off, 8);
        off += 8;
        if (count != n) return false;
        f.resize(n);
        std::memcpy(f.data(), b.data() + off, n * 4);
        off += n * 4;
        return true;
    };
    if (!take(img.rgb, std::size_t(lights) * texels * 3) || !take(img.depth, texels) ||
        !take(img.sky, std::size_t(texels) * 3))
        return "has sections of the wrong size";
    if (checksum) *checksum = b.substr(b.size() - kSumSize);
    return "";
}

void readViewRgb(const fs::path& path, int lights, int texels, int t0, int n, float* out) {
    TURF_CHECK(t0 >= 0 && n >= 0 && t0 + n <= texels, "texel range outside the view");
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0)
        throw InputError(path.string(), "view", std::string("cannot be opened: ") + std::strerror(errno));
    for (int l = 0; l < lights; ++l) {
        const std::size_t bytes = std::size_t(n) * 12;
        const off_t at = off_t(kRgbOffset + (std::size_t(l) * texels + t0) * 12);
        char* dst = reinterpret_cast<char*>(out + std::size_t(l) * n * 3);
        std::size_t got = 0;
        while (got < bytes) {
            ssize_t r = ::pread(fd, dst + got, bytes - got, at + off_t(got));
            if (r <= 0) {
                ::close(fd);
                throw InputError(path.string(), "view", "was cut short while the merge read it");
            }
            got += std::size_t(r);
        }
    }
    ::close(fd);
}

}  // namespace turf
