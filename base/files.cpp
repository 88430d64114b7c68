#include "base/files.h"

#include <unistd.h>
#include <atomic>
#include <cstdio>
#include <fstream>
#include <sstream>

#include <OpenImageIO/hash.h>

#include "base/error.h"

namespace turf {

namespace fs = std::filesystem;

fs::path temporarySibling(const fs::path& dest) {
    static std::atomic<int> counter{0};
    fs::path p = dest;
    if (p.filename().empty()) p = p.parent_path();
    return p.parent_path() /
           (p.filename().string() + ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
}

void commitPath(const fs::path& tmp, const fs::path& dest) {
    std::error_code ec;
    if (fs::is_directory(dest)) {
        fs::path old = temporarySibling(dest);
        fs::rename(dest, old);
        fs::rename(tmp, dest);
        fs::remove_all(old, ec);
    } else {
        fs::rename(tmp, dest);
    }
}

std::string readFileBytes(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    if (!in) throw InputError(p.string(), "(file)", "cannot be opened");
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

void writeFileAtomic(const fs::path& dest, const std::string& bytes) {
    fs::path tmp = temporarySibling(dest);
    {
        std::ofstream out(tmp, std::ios::binary);
        out.write(bytes.data(), std::streamsize(bytes.size()));
        out.close();
        if (!out) {
            std::error_code ec;
            fs::remove(tmp, ec);
            throw InputError(dest.string(), "(file)", "cannot be written");
        }
    }
    commitPath(tmp, dest);
}

std::string checksumHex(const void* data, std::size_t size) {
    unsigned long long h = OIIO::xxhash::XXH64(data, size, 0x7475726655ULL);
    char buf[17];
    std::snprintf(buf, sizeof buf, "%016llx", h);
    return buf;
}

}  // namespace turf
