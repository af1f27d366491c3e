#pragma once
// The running program's build id (the linker's hash of the executable, its GNU build-id
// note) in hex: any change of code or build options changes it. Without one, "unknown".
#include <elf.h>
#include <link.h>

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>

namespace wt {

namespace build_id_detail {

// The main program's PT_NOTE segments (the first object dl_iterate_phdr visits) searched
// for NT_GNU_BUILD_ID.
inline int find_build_id(dl_phdr_info* info, std::size_t, void* out) {
  auto& id = *static_cast<std::string*>(out);
  for (int i = 0; i < info->dlpi_phnum; ++i) {
    const ElfW(Phdr)& ph = info->dlpi_phdr[i];
    if (ph.p_type != PT_NOTE) continue;
    const auto* p = reinterpret_cast<const unsigned char*>(info->dlpi_addr + ph.p_vaddr);
    const unsigned char* end = p + ph.p_memsz;
    while (p + sizeof(ElfW(Nhdr)) <= end) {
      ElfW(Nhdr) note;
      std::memcpy(&note, p, sizeof(note));
      const unsigned char* name = p + sizeof(note);
      const unsigned char* desc = name + ((note.n_namesz + 3) & ~3u);
      const unsigned char* next = desc + ((note.n_descsz + 3) & ~3u);
      if (next > end) break;
      if (note.n_type == NT_GNU_BUILD_ID && note.n_namesz == 4 &&
          std::memcmp(name, "GNU", 4) == 0) {
        char hex[3];
        for (std::uint32_t k = 0; k < note.n_descsz; ++k) {
          std::snprintf(hex, sizeof(hex), "%02x", desc[k]);
          id += hex;
        }
        return 1;
      }
      p = next;
    }
  }
  return 1;  // the main program only
}

}  // namespace build_id_detail

inline const std::string& program_build_id() {
  static const std::string id = [] {
    std::string s;
    dl_iterate_phdr(build_id_detail::find_build_id, &s);
    return s.empty() ? std::string("unknown") : s;
  }();
  return id;
}

}  // namespace wt
