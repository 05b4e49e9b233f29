/* ----------------------------------------------------------------------
   BONDGRAN - bonded-granular rock mechanics for LAMMPS
   SPDX-License-Identifier: GPL-2.0-only

   Run-time registration of the BONDGRAN styles into a stock LAMMPS
   instance (Debian's LAMMPS has no PLUGIN package): creators are inserted
   into force->pair_map, modify->fix_map and input->command_map.

   `clear` deletes Force and Modify and creates them anew from LAMMPS' own
   style lists, so the styles registered here would be gone after it. The
   first registration therefore routes the library's calls of LAMMPS::create()
   (PLT calls of liblammps into itself, from the constructor and from
   Input::clear) through create_hook(), which runs the original and registers
   the styles again into the instance if it was registered before. The routing replaces one entry of liblammps' global
   offset table (found by its relocation, made writable for the store only),
   so it needs no executable of our own and works from Python's lammps module
   too. If the entry is not found (another build of LAMMPS), registration
   still works and a message says that styles do not survive clear.
------------------------------------------------------------------------- */

#include "bondgran_register.h"

#include "comm.h"
#include "error.h"
#include "force.h"
#include "input.h"
#include "lammps.h"
#include "modify.h"
#include "utils.h"

#include "BONDGRAN/bondgran_styles.h"

#include <dlfcn.h>
#include <elf.h>
#include <link.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cstdint>
#include <cstring>
#include <mutex>
#include <set>
#include <string>

using namespace LAMMPS_NS;

namespace {

using CreateFn = void (*)(LAMMPS *);
constexpr const char *CREATE_SYMBOL = "_ZN9LAMMPS_NS6LAMMPS6createEv";    // LAMMPS::create()

std::mutex hook_mutex;
CreateFn original_create = nullptr;    // liblammps' LAMMPS::create
int hook_state = 0;                    // 0 not tried, 1 installed, -1 not possible
// registered instances (a new instance at the address of a deleted one gets
// the styles too: harmless, the pointer is the live `this` of create)
std::set<LAMMPS *> instances;

int register_styles(LAMMPS *lmp, bool again);

void create_hook(LAMMPS *lmp)
{
  original_create(lmp);
  bool known;
  {
    std::lock_guard<std::mutex> lock(hook_mutex);
    known = instances.count(lmp) != 0;
  }
  if (known) register_styles(lmp, true);
}

struct GotSearch {
  const char *symbol;
  void **slot;
  bool relro;    // the slot lies in the object's read-only-after-relocation range
};

// the address of an ELF dynamic entry: glibc has already relocated the
// pointer-valued ones in place, other loaders may not have
inline uintptr_t dyn_addr(const dl_phdr_info *info, ElfW(Addr) value)
{
  return (value < info->dlpi_addr) ? info->dlpi_addr + value : value;
}

int find_got_slot(dl_phdr_info *info, size_t, void *data)
{
  auto *search = static_cast<GotSearch *>(data);
  if (search->slot) return 1;
  const ElfW(Dyn) *dyn = nullptr;
  for (int k = 0; k < info->dlpi_phnum; k++)
    if (info->dlpi_phdr[k].p_type == PT_DYNAMIC)
      dyn = reinterpret_cast<const ElfW(Dyn) *>(info->dlpi_addr + info->dlpi_phdr[k].p_vaddr);
  if (!dyn) return 0;
  uintptr_t jmprel = 0, symtab = 0, strtab = 0;
  size_t pltrelsz = 0;
  bool rela = false;
  for (; dyn->d_tag != DT_NULL; dyn++) {
    if (dyn->d_tag == DT_JMPREL) jmprel = dyn_addr(info, dyn->d_un.d_ptr);
    if (dyn->d_tag == DT_PLTRELSZ) pltrelsz = dyn->d_un.d_val;
    if (dyn->d_tag == DT_SYMTAB) symtab = dyn_addr(info, dyn->d_un.d_ptr);
    if (dyn->d_tag == DT_STRTAB) strtab = dyn_addr(info, dyn->d_un.d_ptr);
    if (dyn->d_tag == DT_PLTREL) rela = (dyn->d_un.d_val == DT_RELA);
  }
  if (!jmprel || !symtab || !strtab || !rela) return 0;
  const auto *rel = reinterpret_cast<const ElfW(Rela) *>(jmprel);
  const auto *sym = reinterpret_cast<const ElfW(Sym) *>(symtab);
  const char *str = reinterpret_cast<const char *>(strtab);
  for (size_t k = 0; k < pltrelsz / sizeof(ElfW(Rela)); k++) {
    const size_t isym = ELF64_R_SYM(rel[k].r_info);
    if (isym == 0) continue;
    if (strcmp(str + sym[isym].st_name, search->symbol) == 0) {
      search->slot = reinterpret_cast<void **>(info->dlpi_addr + rel[k].r_offset);
      const auto at = reinterpret_cast<uintptr_t>(search->slot);
      for (int h = 0; h < info->dlpi_phnum; h++) {
        const ElfW(Phdr) &ph = info->dlpi_phdr[h];
        const uintptr_t lo = info->dlpi_addr + ph.p_vaddr;
        if (ph.p_type == PT_GNU_RELRO && at >= lo && at < lo + ph.p_memsz) search->relro = true;
      }
      return 1;
    }
  }
  return 0;
}

// route liblammps' calls of LAMMPS::create() through create_hook (once)
void install_create_hook()
{
  if (hook_state != 0) return;
  hook_state = -1;
  GotSearch search{CREATE_SYMBOL, nullptr, false};
  dl_iterate_phdr(&find_got_slot, &search);
  if (!search.slot) return;
  // the slot holds the resolved LAMMPS::create (BIND_NOW) or the PLT stub
  // that resolves it (lazy binding): take the function itself from the symbol
  auto *real = reinterpret_cast<CreateFn>(dlsym(RTLD_DEFAULT, CREATE_SYMBOL));
  if (!real) return;
  original_create = real;
  const long page = sysconf(_SC_PAGESIZE);
  auto *start = reinterpret_cast<void *>(reinterpret_cast<uintptr_t>(search.slot) &
                                         ~static_cast<uintptr_t>(page - 1));
  // with BIND_NOW the table is read-only after relocation (RELRO): writable for
  // the store only; with lazy binding it stays writable (the loader fills it)
  if (mprotect(start, (size_t) page, PROT_READ | PROT_WRITE) != 0) return;
  *search.slot = reinterpret_cast<void *>(&create_hook);
  if (search.relro) mprotect(start, (size_t) page, PROT_READ);
  hook_state = 1;
}

int register_styles(LAMMPS *lmp, bool again)
{
  std::string names, kept;
  for (const BondgranStyles::Style &style : BondgranStyles::STYLES) {
    // a style the host LAMMPS ships itself (newer GRANULAR: damping/cundall) is kept
    if (style.host_may_have && BondgranStyles::host_has(lmp, style)) {
      kept += fmt::format(" ({}: the host's own)", style.name);
      continue;
    }
    if (style.kind == BondgranStyles::Kind::PAIR)
      (*lmp->force->pair_map)[style.name] = style.pair;
    else if (style.kind == BondgranStyles::Kind::FIX)
      (*lmp->modify->fix_map)[style.name] = style.fix;
    else
      (*lmp->input->command_map)[style.name] = style.command;
    if (!style.internal) names += (names.empty() ? "" : ", ") + BondgranStyles::label(style);
  }
  if (lmp->comm->me == 0) {
    if (again)
      utils::logmesg(lmp, "BONDGRAN styles registered again after clear\n");
    else
      utils::logmesg(lmp, "BONDGRAN styles registered: {}{}{}\n", names, kept,
                     hook_state == 1 ? ""
                                     : "; they do not survive clear (call bondgran_register "
                                       "again after it)");
  }
  return 0;
}

}    // namespace

extern "C" int bondgran_register(void *handle)
{
  if (!handle) return 1;
  auto *lmp = static_cast<LAMMPS *>(handle);
  {
    std::lock_guard<std::mutex> lock(hook_mutex);
    install_create_hook();
    instances.insert(lmp);
  }
  return register_styles(lmp, false);
}
