// turf-replay is built on Debian 12 (glibc 2.36) and must start on the GPU
// servers' older C libraries. Its static libstdc++ and libgcc reference two
// recent glibc functions; defined here, the link resolves them to these and
// the runner needs glibc 2.34 (RHEL 9, Ubuntu 22.04) instead of 2.36
// (tests/kit_test.sh checks the version). Hidden: the driver's libraries
// the runner loads keep the C library's own. Only in turf-replay's static
// build: turf and the sanitizer builds use the C library's.
#include <dlfcn.h>
#include <link.h>
#include <sys/random.h>

#include <cstdint>
#include <cstdlib>

extern "C" {

// glibc 2.36. libstdc++ 12's std::random_device source, which the runner
// never uses (it draws nothing at random); correct all the same.
[[gnu::visibility("hidden")]] std::uint32_t arc4random(void) noexcept {
    std::uint32_t v = 0;
    while (getrandom(&v, sizeof v, 0) != ssize_t(sizeof v)) {
    }
    return v;
}

// glibc 2.35. libgcc's unwinder asks it for the object holding a code
// address and that object's PT_GNU_EH_FRAME (every thrown exception does);
// the same answer from dl_iterate_phdr (glibc 2.2.4), which is what libgcc
// used before 2.35.
[[gnu::visibility("hidden")]] int _dl_find_object(void* address, struct dl_find_object* result) noexcept {
    struct Search {
        std::uintptr_t pc;
        struct dl_find_object* out;
        bool found;
    } search{reinterpret_cast<std::uintptr_t>(address), result, false};
    dl_iterate_phdr(
        [](struct dl_phdr_info* info, std::size_t, void* data) -> int {
            Search& s = *static_cast<Search*>(data);
            std::uintptr_t lo = UINTPTR_MAX, hi = 0;
            bool inside = false;
            void* ehFrame = nullptr;
            for (int i = 0; i < info->dlpi_phnum; ++i) {
                const ElfW(Phdr)& p = info->dlpi_phdr[i];
                const std::uintptr_t start = info->dlpi_addr + p.p_vaddr;
                if (p.p_type == PT_LOAD) {
                    lo = start < lo ? start : lo;
                    hi = start + p.p_memsz > hi ? start + p.p_memsz : hi;
                    inside |= s.pc >= start && s.pc < start + p.p_memsz;
                } else if (p.p_type == PT_GNU_EH_FRAME) {
                    ehFrame = reinterpret_cast<void*>(start);
                }
            }
            if (!inside) return 0;
            *s.out = {};
            s.out->dlfo_map_start = reinterpret_cast<void*>(lo);
            s.out->dlfo_map_end = reinterpret_cast<void*>(hi);
            s.out->dlfo_link_map = nullptr;
            s.out->dlfo_eh_frame = ehFrame;
            s.found = true;
            return 1;
        },
        &search);
    return search.found ? 0 : -1;
}

}  // extern "C"
