#include "thermo/hw/version.h"

#include <elf.h>
#include <link.h>

#include <cstddef>
#include <cstring>
#include <string>

namespace thermo::hw {
namespace {

// dl_iterate_phdr callback: the NT_GNU_BUILD_ID note of the first object
// listed, the main program, as hex into *(std::string*)data.
int MainProgramBuildId(struct dl_phdr_info* info, std::size_t, void* data) {
  auto* id = static_cast<std::string*>(data);
  for (int i = 0; i < info->dlpi_phnum && id->empty(); ++i) {
    const ElfW(Phdr)& segment = info->dlpi_phdr[i];
    if (segment.p_type != PT_NOTE) continue;
    const std::size_t align = segment.p_align == 8 ? 8 : 4;
    const auto pad = [align](std::size_t n) { return (n + align - 1) & ~(align - 1); };
    const char* p = reinterpret_cast<const char*>(info->dlpi_addr + segment.p_vaddr);
    const char* const end = p + segment.p_memsz;
    while (p + sizeof(ElfW(Nhdr)) <= end) {
      ElfW(Nhdr) note;
      std::memcpy(&note, p, sizeof note);
      const char* name = p + sizeof note;
      const char* desc = name + pad(note.n_namesz);
      if (desc + note.n_descsz > end) break;
      if (note.n_type == NT_GNU_BUILD_ID && note.n_namesz == 4 &&
          std::memcmp(name, "GNU", 4) == 0) {
        static const char kHex[] = "0123456789abcdef";
        for (std::size_t k = 0; k < note.n_descsz; ++k) {
          const auto byte = static_cast<unsigned char>(desc[k]);
          id->push_back(kHex[byte >> 4]);
          id->push_back(kHex[byte & 15]);
        }
        break;
      }
      p = desc + pad(note.n_descsz);
    }
  }
  return 1;  // the main program only
}

}  // namespace

const char* SoftwareVersion() { return "thermo 0.1.0"; }

const char* BuildId() {
  static const std::string id = [] {
    std::string found;
    dl_iterate_phdr(MainProgramBuildId, &found);
    return found.empty() ? std::string("unknown") : found;
  }();
  return id.c_str();
}

}  // namespace thermo::hw
