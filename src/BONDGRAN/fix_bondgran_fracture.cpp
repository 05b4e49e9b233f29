/* ----------------------------------------------------------------------
   BONDGRAN - bonded-granular rock mechanics for LAMMPS
   SPDX-License-Identifier: GPL-2.0-only

   fix ID group-ID bondgran/fracture N file [append yes|no] [header yes|no]
       [events yes|no] [radius R] [window T] [catalogue F]

   Logs every bond rupture of pair_style bondgran that involves an atom of
   the group: the pair style reports ruptures of each force evaluation on
   the rank that evaluated the pair; this fix copies them every step into a
   local buffer, gathers them from all ranks every N steps (and at the end
   of a run and before a restart file is written), writes them sorted from
   rank 0 in one block and flushes the file.  It also keeps global rupture
   counters and per-atom broken-bond counts and damage. With events yes it
   clusters the ruptures into acoustic-emission events with moment tensors
   (bondgran_ae.h) and writes their catalogue (doc/fix_bondgran_fracture.rst).
------------------------------------------------------------------------- */

#include "fix_bondgran_fracture.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "group.h"
#include "memory.h"
#include "modify.h"
#include "update.h"
#include "utils.h"

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iterator>
#include <unistd.h>
#include <unordered_map>

using namespace LAMMPS_NS;
using namespace FixConst;

namespace {
// per-atom columns
constexpr int COL_INTACT = 0, COL_TENSILE = 1, COL_SHEAR = 2, COL_DAMAGE = 3, NCOLS = 4;
// layout version of the global restart record
constexpr double RESTART_VERSION = 1.0;
constexpr int NRESTART = 11;

bool parse_yes_no(const char *kw, const char *val, Error *error)
{
  if (strcmp(val, "yes") == 0) return true;
  if (strcmp(val, "no") == 0) return false;
  error->all(FLERR, "Illegal fix bondgran/fracture command: {} must be yes or no (got '{}')", kw,
             val);
  return false;
}

// the file without a last line that has no newline (a run killed while
// writing): truncated to the end of the last complete line. Returns the number
// of bytes removed, 0 if the file ends in a newline or does not exist, -1 on a
// read or truncate error (errno set).
long drop_partial_last_line(const std::string &name)
{
  FILE *f = fopen(name.c_str(), "rb");
  if (f == nullptr) return 0;
  long size = -1, keep = 0;
  if (fseek(f, 0, SEEK_END) == 0) size = ftell(f);
  if (size <= 0) {
    fclose(f);
    return size < 0 ? -1 : 0;
  }
  char chunk[4096];
  long pos = size;
  bool found = false;
  while (pos > 0 && !found) {
    const long n = (pos < (long) sizeof(chunk)) ? pos : (long) sizeof(chunk);
    pos -= n;
    if (fseek(f, pos, SEEK_SET) != 0 || fread(chunk, 1, (size_t) n, f) != (size_t) n) {
      fclose(f);
      return -1;
    }
    for (long k = n - 1; k >= 0; k--)
      if (chunk[k] == '\n') {
        keep = pos + k + 1;
        found = true;
        break;
      }
  }
  fclose(f);
  if (keep == size) return 0;
  if (truncate(name.c_str(), (off_t) keep) != 0) return -1;
  return size - keep;
}

bool event_less(const BondgranEvent &a, const BondgranEvent &b)
{
  if (a.step != b.step) return a.step < b.step;
  if (a.id1 != b.id1) return a.id1 < b.id1;
  return a.id2 < b.id2;
}
}    // namespace

/* ---------------------------------------------------------------------- */

FixBondgranFracture::FixBondgranFracture(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), pair(nullptr), sync_every(0), fp(nullptr), append_flag(0), header_flag(1),
    ntotal(0), ntensile(0), nshear(0), ninterval(0), ninterval_shear(0), naccum(0), naccum_shear(0),
    last_sync_step(-1), run_start_total(0), intact_step(-1), intact_cached(0), time_offset(0.0),
    restart_time(0.0), offset_pending(0), array(nullptr), ae_flag(0), ae_radius(0.0),
    ae_window(0.0), ae_units_nm(1.0), ae_fp(nullptr), ae_mark(0), ae_nevents(0), ae_last_step(0)
{
  if (narg < 5)
    error->all(FLERR,
               "Illegal fix bondgran/fracture command: fix ID group-ID bondgran/fracture N file "
               "[append yes|no] [header yes|no] [events yes|no] [radius R] [window T] "
               "[catalogue F]");

  sync_every = utils::inumeric(FLERR, arg[3], false, lmp);
  if (sync_every <= 0)
    error->all(FLERR, "Illegal fix bondgran/fracture command: N must be > 0 (got {})", arg[3]);
  filename = arg[4];

  int iarg = 5;
  while (iarg < narg) {
    if (strcmp(arg[iarg], "append") == 0 || strcmp(arg[iarg], "header") == 0) {
      if (iarg + 2 > narg)
        error->all(FLERR,
                   "Illegal fix bondgran/fracture command: keyword {} needs a value (yes or no)",
                   arg[iarg]);
      const bool v = parse_yes_no(arg[iarg], arg[iarg + 1], error);
      if (arg[iarg][0] == 'a')
        append_flag = v ? 1 : 0;
      else
        header_flag = v ? 1 : 0;
      iarg += 2;
    } else if (strcmp(arg[iarg], "events") == 0 || strcmp(arg[iarg], "radius") == 0 ||
               strcmp(arg[iarg], "window") == 0 || strcmp(arg[iarg], "catalogue") == 0) {
      if (iarg + 2 > narg)
        error->all(FLERR, "Illegal fix bondgran/fracture command: keyword {} needs a value",
                   arg[iarg]);
      const char *kw = arg[iarg], *val = arg[iarg + 1];
      if (kw[0] == 'e') {
        ae_flag = parse_yes_no(kw, val, error) ? 1 : 0;
      } else if (kw[0] == 'c') {
        ae_filename = val;
      } else {
        const double v = utils::numeric(FLERR, val, false, lmp);
        if (!std::isfinite(v) || v <= 0.0)
          error->all(FLERR, "Illegal fix bondgran/fracture command: {} must be > 0 (got {})", kw,
                     val);
        if (kw[0] == 'r')
          ae_radius = v;
        else
          ae_window = v;
      }
      iarg += 2;
    } else {
      error->all(FLERR, "Illegal fix bondgran/fracture command: unknown keyword '{}'", arg[iarg]);
    }
  }

  pair = find_pair();
  if (pair == nullptr) error->all(FLERR, "fix bondgran/fracture requires pair_style bondgran");
  if (ae_filename.empty()) {
    // fractures.txt -> fractures.events.txt
    const size_t dot = filename.rfind('.'), slash = filename.rfind('/');
    if (dot != std::string::npos && (slash == std::string::npos || dot > slash))
      ae_filename = filename.substr(0, dot) + ".events" + filename.substr(dot);
    else
      ae_filename = filename + ".events";
  }
  if (ae_flag) {
    // Mw is defined for M0 in N m
    if (strcmp(update->unit_style, "si") == 0)
      ae_units_nm = 1.0;
    else if (strcmp(update->unit_style, "cgs") == 0)
      ae_units_nm = 1.0e-7;
    else
      error->all(FLERR,
                 "fix bondgran/fracture events yes needs units si or cgs (the moment magnitude "
                 "is defined for moments in N m; got units {})",
                 update->unit_style);
    if (same_file(ae_filename, filename))
      error->all(FLERR,
                 "Illegal fix bondgran/fracture command: catalogue {} is the rupture file; give "
                 "it another name",
                 ae_filename);
  }

  // two fixes writing one file would interleave (and, with append, truncate)
  // each other's lines
  for (int k = 0; k < modify->nfix; k++) {
    auto *other = dynamic_cast<FixBondgranFracture *>(modify->fix[k]);
    if (other == nullptr || other == this || strcmp(other->id, id) == 0) continue;
    if (same_file(other->filename, filename) ||
        (ae_flag && other->ae_flag && same_file(other->ae_filename, ae_filename)))
      error->all(FLERR,
                 "Illegal fix bondgran/fracture command: file {} is already written by fix {}; "
                 "give each fix bondgran/fracture its own file",
                 filename, other->id);
  }
  pair->record_events++;

  nevery = 1;    // copy the pair's events after every step
  restart_global = 1;
  restart_peratom = 1;
  create_attribute = 1;
  vector_flag = 1;
  size_vector = 7;
  global_freq = 1;
  extvector = 0;
  peratom_flag = 1;
  size_peratom_cols = NCOLS;
  peratom_freq = sync_every;
  maxexchange = NCOLS;

  // per-atom storage, migrating with the atoms and stored in restart files
  grow_arrays(atom->nmax);
  atom->add_callback(Atom::GROW);
  atom->add_callback(Atom::RESTART);
  for (int i = 0; i < atom->nlocal; i++) set_arrays(i);

  pending.reserve(64);

  // event file: rank 0 opens it; the outcome is shared so all ranks stop together
  int ok = 1;
  std::string why;
  if (comm->me == 0) {
    // when appending, the header is written again: it marks where a continued
    // run starts (readers treat '#' lines as comments)
    // a killed run may have left a partial last line: cut it before anything
    // is appended, or the next header would be glued to it
    long cut = append_flag ? drop_partial_last_line(filename) : 0;
    if (cut > 0)
      utils::logmesg(lmp,
                     "fix bondgran/fracture {}: removed an incomplete last line ({} bytes) "
                     "from {}\n",
                     id, cut, filename);
    fp = (cut < 0) ? nullptr : fopen(filename.c_str(), append_flag ? "a" : "w");
    if (fp == nullptr) {
      ok = 0;
      why = utils::getsyserror();
    } else if (header_flag) {
      const std::string head = fmt::format(
          "# bondgran/fracture events, fix {} group {}, units {}\n"
          "# columns: step time id1 id2 mode x y z nx ny nz fn fs d0 energy\n"
          "# mode 1 = tensile, 2 = shear; (x,y,z) contact point; (nx,ny,nz) unit contact "
          "normal from id2 to id1; fn, fs normal and tangential force magnitudes just before "
          "rupture; d0 bond reference distance; energy elastic energy released\n",
          id, group->names[igroup], update->unit_style);
      if (fwrite(head.data(), 1, head.size(), fp) != head.size() || fflush(fp) != 0) {
        ok = 0;
        why = utils::getsyserror();
      }
    }
  }
  MPI_Bcast(&ok, 1, MPI_INT, 0, world);
  if (!ok) error->all(FLERR, "fix bondgran/fracture: cannot open file {}: {}", filename, why);

  // event catalogue (rank 0)
  if (ae_flag) {
    if (comm->me == 0) {
      long cut = append_flag ? drop_partial_last_line(ae_filename) : 0;
      ae_fp = (cut < 0) ? nullptr : fopen(ae_filename.c_str(), append_flag ? "a" : "w");
      if (ae_fp == nullptr) {
        ok = 0;
        why = utils::getsyserror();
      } else if (header_flag) {
        const std::string head = fmt::format(
            "# bondgran/fracture acoustic-emission events, fix {} group {}, units {}\n"
            "# columns: step time x y z Mw M0 Mxx Myy Mzz Mxy Mxz Myz nbreaks tensile shear "
            "iso dc clvd duration closed\n"
            "# step, time of the first rupture; (x,y,z) centroid of the ruptures; M0 = "
            "sqrt(sum Mij^2/2) and Mij (force*distance units) at the largest M0 of the event "
            "(Hazzard & Young 2002: change of the contact forces on the outside particles times "
            "the arm from the centroid); Mw = (2/3) log10(M0 [N m]) - 6.07; nbreaks ruptures, "
            "tensile and shear shares; iso dc clvd shares of Vavrycuk (2015), |iso|+dc+|clvd| = "
            "1; duration from the first to the last rupture; closed = step the event was "
            "closed at\n",
            id, group->names[igroup], update->unit_style);
        if (fwrite(head.data(), 1, head.size(), ae_fp) != head.size() || fflush(ae_fp) != 0) {
          ok = 0;
          why = utils::getsyserror();
        }
      }
    }
    MPI_Bcast(&ok, 1, MPI_INT, 0, world);
    if (!ok) error->all(FLERR, "fix bondgran/fracture: cannot open file {}: {}", ae_filename, why);
  }

  if (comm->me == 0)
    utils::logmesg(lmp,
                   "fix bondgran/fracture {}: bond ruptures of group {} to {} every {} steps{}\n",
                   id, group->names[igroup], filename, sync_every, append_flag ? " (append)" : "");
}

/* ---------------------------------------------------------------------- */

FixBondgranFracture::~FixBondgranFracture()
{
  if (copymode) return;
  // at LAMMPS' exit force is deleted before modify (and nulled)
  if (force && pair && find_pair() == pair) pair->record_events--;
  if (fp) fclose(fp);
  // the events still open at the end: their record so far (data identical on
  // all ranks, written by rank 0)
  if (ae && ae_fp) ae_close(ae->close_all(), ae_last_step);
  if (ae_fp) fclose(ae_fp);
  if (atom) {
    atom->delete_callback(id, Atom::GROW);
    atom->delete_callback(id, Atom::RESTART);
  }
  memory->destroy(array);
}

/* ---------------------------------------------------------------------- */

int FixBondgranFracture::setmask()
{
  return END_OF_STEP | POST_RUN | MIN_POST_FORCE;
}

bool FixBondgranFracture::same_file(const std::string &a, const std::string &b)
{
  if (a == b) return true;
  char *ra = realpath(a.c_str(), nullptr);
  char *rb = realpath(b.c_str(), nullptr);
  const bool same = ra && rb && strcmp(ra, rb) == 0;
  free(ra);
  free(rb);
  return same;
}

PairBondgran *FixBondgranFracture::find_pair() const
{
  return dynamic_cast<PairBondgran *>(force->pair_match("bondgran", 1));
}

/* ---------------------------------------------------------------------- */

void FixBondgranFracture::init()
{
  PairBondgran *p = find_pair();
  if (p == nullptr) error->all(FLERR, "fix bondgran/fracture requires pair_style bondgran");
  if (p != pair) {
    // the pair style was re-defined: the old instance is gone
    pair = p;
    pair->record_events++;
  }
  intact_step = -1;
}

void FixBondgranFracture::setup(int /*vflag*/)
{
  intact_step = -1;
  // bonds found beyond their rupture length at the setup list build
  if (!pair->events.empty()) collect();
  run_start_total = ntotal;
  // LAMMPS does not keep the elapsed time in restart files: continue the
  // event times from the value stored by this fix at the restart step
  if (offset_pending) {
    if (update->ntimestep == last_sync_step) time_offset = restart_time - elapsed_time(0.0);
    offset_pending = 0;
  }
  refresh_peratom();
  if (ae_flag) ae_setup();
}

void FixBondgranFracture::min_setup(int vflag)
{
  setup(vflag);
}

/* ----------------------------------------------------------------------
   every step: keep this rank's events of the group; every N steps: sync
------------------------------------------------------------------------- */

void FixBondgranFracture::end_of_step()
{
  ae_mark = pending.size();
  if (!pair->events.empty()) collect();
  if (ae_flag) ae_step();
  if (update->ntimestep % sync_every == 0) sync(true);
}

// minimisation has no end_of_step: take the events after each force evaluation
void FixBondgranFracture::min_post_force(int /*vflag*/)
{
  if (!pair->events.empty()) collect();
}

void FixBondgranFracture::collect()
{
  for (const BondgranEvent &e : pair->events)
    if ((e.mask1 | e.mask2) & groupbit) {
      pending.push_back(e);
      pending.back().time += time_offset;
    }
}

void FixBondgranFracture::post_run()
{
  sync(false);
  if (comm->me == 0)
    utils::logmesg(lmp,
                   "fix bondgran/fracture {}: {} bond ruptures in this run, {} in total ({} "
                   "tensile, {} shear)\n",
                   id, ntotal - run_start_total, ntotal, ntensile, nshear);
}

/* ----------------------------------------------------------------------
   gather the events of all ranks, update counters and per-atom counts,
   write them from rank 0 (collective)
   interval_end: the step closes an N-step interval (global vector [5],[6])
------------------------------------------------------------------------- */

void FixBondgranFracture::sync(bool interval_end)
{
  const bigint nmine = (bigint) pending.size();
  bigint nall = 0;
  MPI_Allreduce(&nmine, &nall, 1, MPI_LMP_BIGINT, MPI_SUM, world);

  if (nall > 0) {
    const bigint bytes_all = nall * (bigint) sizeof(BondgranEvent);
    if (bytes_all > INT_MAX)
      error->all(FLERR,
                 "fix bondgran/fracture: {} events in one interval are too many to gather; use a "
                 "smaller N",
                 nall);
    const int nprocs = comm->nprocs;
    const int mybytes = (int) (nmine * (bigint) sizeof(BondgranEvent));
    recvcounts.resize(nprocs);
    displs.resize(nprocs);
    MPI_Allgather(&mybytes, 1, MPI_INT, recvcounts.data(), 1, MPI_INT, world);
    displs[0] = 0;
    for (int p = 1; p < nprocs; p++) displs[p] = displs[p - 1] + recvcounts[p - 1];
    gathered.resize((size_t) nall);
    MPI_Allgatherv(pending.data(), mybytes, MPI_BYTE, gathered.data(), recvcounts.data(),
                   displs.data(), MPI_BYTE, world);
    pending.clear();

    // identical order whatever the decomposition
    std::sort(gathered.begin(), gathered.end(), event_less);

    // per-atom broken counts of owned group atoms
    double **arr = array;
    const int nlocal = atom->nlocal;
    const int *mask = atom->mask;
    std::unordered_map<tagint, int> hash;
    const bool use_map = atom->map_style != Atom::MAP_NONE;
    if (!use_map) {
      hash.reserve((size_t) nlocal);
      for (int i = 0; i < nlocal; i++) hash[atom->tag[i]] = i;
    }
    auto local_index = [&](tagint tag) -> int {
      if (use_map) return atom->map(tag);
      auto it = hash.find(tag);
      return it == hash.end() ? -1 : it->second;
    };

    bigint nt = 0, ns = 0;
    for (const BondgranEvent &e : gathered) {
      const int col = (e.mode == BondGran::Break::SHEAR) ? COL_SHEAR : COL_TENSILE;
      if (e.mode == BondGran::Break::SHEAR)
        ns++;
      else
        nt++;
      for (tagint t : {e.id1, e.id2}) {
        const int i = local_index(t);
        if (i >= 0 && i < nlocal && (mask[i] & groupbit)) arr[i][col] += 1.0;
      }
    }
    ntotal += nall;
    ntensile += nt;
    nshear += ns;
    naccum += nall;
    naccum_shear += ns;

    if (comm->me == 0) write_block(gathered.data(), gathered.size());

    // intact counts need the pair's current neighbour list: only inside a run
    // (between runs, setup() of the next run refreshes them)
    if (update->whichflag != 0) refresh_peratom();
  }

  if (interval_end) {
    ninterval = naccum;
    ninterval_shear = naccum_shear;
    naccum = naccum_shear = 0;
  }
  last_sync_step = update->ntimestep;
}

/* ----------------------------------------------------------------------
   format all lines into one buffer, one fwrite, then flush (rank 0)
------------------------------------------------------------------------- */

void FixBondgranFracture::write_block(const BondgranEvent *ev, size_t n)
{
  if (fp == nullptr || n == 0) return;
  block.clear();
  block.reserve(n * 220);
  auto out = std::back_inserter(block);
  for (size_t k = 0; k < n; k++) {
    const BondgranEvent &e = ev[k];
    fmt::format_to(out,
                   "{} {:.12g} {} {} {} {:.12g} {:.12g} {:.12g} {:.12g} {:.12g} {:.12g} {:.12g} "
                   "{:.12g} {:.12g} {:.12g}\n",
                   e.step, e.time, e.id1, e.id2, static_cast<int>(e.mode), e.x[0], e.x[1], e.x[2],
                   e.n[0], e.n[1], e.n[2], e.fn, e.fs, e.d0, e.energy);
  }
  if (fwrite(block.data(), 1, block.size(), fp) != block.size() || fflush(fp) != 0)
    error->one(FLERR, "fix bondgran/fracture: error writing file {}: {}", filename,
               utils::getsyserror());
}

/* ----------------------------------------------------------------------
   per-atom intact bonds (collective) and damage
------------------------------------------------------------------------- */

void FixBondgranFracture::refresh_peratom()
{
  const int nlocal = atom->nlocal;
  scratch.resize((size_t) (nlocal > 0 ? nlocal : 1));
  pair->count_bonds_per_atom(scratch.data());
  const int *mask = atom->mask;
  for (int i = 0; i < nlocal; i++) {
    double *a = array[i];
    a[COL_INTACT] = (mask[i] & groupbit) ? scratch[i] : 0.0;
    const double broken = a[COL_TENSILE] + a[COL_SHEAR];
    const double all = a[COL_INTACT] + broken;
    a[COL_DAMAGE] = (all > 0.0) ? broken / all : 0.0;
  }
}

/* ----------------------------------------------------------------------
   global vector: [1] total, [2] tensile, [3] shear (including events not yet
   written), [4] intact bonds, [5] last N-step interval, [6] of which shear,
   [7] acoustic-emission events closed (written) so far in this fix's life.
   Collective for [1]-[4]: called on all ranks (thermo, variables, fixes).
------------------------------------------------------------------------- */

double FixBondgranFracture::compute_vector(int n)
{
  if (n <= 2) {
    bigint loc[3] = {(bigint) pending.size(), 0, 0}, all[3];
    for (const BondgranEvent &e : pending) loc[(e.mode == BondGran::Break::SHEAR) ? 2 : 1]++;
    MPI_Allreduce(loc, all, 3, MPI_LMP_BIGINT, MPI_SUM, world);
    if (n == 0) return (double) (ntotal + all[0]);
    if (n == 1) return (double) (ntensile + all[1]);
    return (double) (nshear + all[2]);
  }
  if (n == 3) {
    if (intact_step != update->ntimestep) {
      intact_cached = pair->count_intact_bonds();
      intact_step = update->ntimestep;
    }
    return (double) intact_cached;
  }
  if (n == 4) return (double) ninterval;
  if (n == 5) return (double) ninterval_shear;
  if (n == 6) return (double) ae_nevents;
  return 0.0;
}

/* ----------------------------------------------------------------------
   global restart: counters; events are synced (and written) first
------------------------------------------------------------------------- */

void FixBondgranFracture::write_restart(FILE *fpr)
{
  sync(false);
  // open events are closed (written) here, not stored in the restart file
  if (ae) ae_close(ae->close_all(), update->ntimestep);
  if (comm->me == 0) {
    double list[NRESTART] = {
        RESTART_VERSION,     (double) ntotal,          (double) ntensile,
        (double) nshear,     (double) ninterval,       (double) ninterval_shear,
        (double) naccum,     (double) naccum_shear,    (double) last_sync_step,
        (double) sync_every, elapsed_time(time_offset)};
    int size = NRESTART * sizeof(double);
    fwrite(&size, sizeof(int), 1, fpr);
    fwrite(list, sizeof(double), NRESTART, fpr);
  }
}

void FixBondgranFracture::restart(char *buf)
{
  auto *list = reinterpret_cast<double *>(buf);
  if (list[0] != RESTART_VERSION)
    error->all(FLERR, "fix bondgran/fracture {}: restart data of an unknown layout", id);
  ntotal = (bigint) list[1];
  ntensile = (bigint) list[2];
  nshear = (bigint) list[3];
  ninterval = (bigint) list[4];
  ninterval_shear = (bigint) list[5];
  naccum = (bigint) list[6];
  naccum_shear = (bigint) list[7];
  last_sync_step = (bigint) list[8];
  restart_time = list[10];
  offset_pending = 1;
  if (append_flag && comm->me == 0) {
    truncate_file_after(filename, fp, last_sync_step, 0);
    // catalogue lines: by the step of closing (column 21)
    if (ae_fp) truncate_file_after(ae_filename, ae_fp, last_sync_step, 20);
  }
}

double FixBondgranFracture::elapsed_time(double offset) const
{
  return step_time(update) + offset;
}

/* ----------------------------------------------------------------------
   continuing a file after a restart: drop event lines later than the
   restart step (written by a run that went on past its restart file and was
   then killed) and any incomplete last line, so no rupture appears twice
------------------------------------------------------------------------- */

void FixBondgranFracture::truncate_file_after(const std::string &filename, FILE *&fp, bigint step,
                                              int column)
{
  if (fp == nullptr) return;
  FILE *in = fopen(filename.c_str(), "r");
  if (in == nullptr) return;
  std::string kept, line;
  bigint dropped = 0;
  bool changed = false;
  char chunk[4096];
  bool eof = false;
  while (!eof) {
    line.clear();
    bool complete = false;
    while (fgets(chunk, sizeof(chunk), in)) {
      line += chunk;
      if (!line.empty() && line.back() == '\n') {
        complete = true;
        break;
      }
    }
    if (!complete) {
      eof = true;
      if (!line.empty()) changed = true;    // partial last line: drop it
      break;
    }
    if (line[0] != '#' && line[0] != '\n') {
      // the column-th whitespace-separated field
      const char *p = line.c_str();
      for (int c = 0; c < column && *p; c++) {
        while (*p == ' ' || *p == '\t') p++;
        while (*p && *p != ' ' && *p != '\t' && *p != '\n') p++;
      }
      char *end = nullptr;
      errno = 0;
      const long long s = strtoll(p, &end, 10);
      if (end != p && errno == 0 && s > step) {
        dropped++;
        changed = true;
        continue;
      }
    }
    kept += line;
  }
  fclose(in);
  if (!changed) return;

  fclose(fp);
  fp = nullptr;
  const std::string tmp = filename + ".tmp";
  FILE *outf = fopen(tmp.c_str(), "w");
  if (outf == nullptr)
    error->one(FLERR, "fix bondgran/fracture: cannot open file {}: {}", tmp, utils::getsyserror());
  if (fwrite(kept.data(), 1, kept.size(), outf) != kept.size() || fclose(outf) != 0)
    error->one(FLERR, "fix bondgran/fracture: error writing file {}: {}", tmp,
               utils::getsyserror());
  if (rename(tmp.c_str(), filename.c_str()) != 0)
    error->one(FLERR, "fix bondgran/fracture: cannot replace file {}: {}", filename,
               utils::getsyserror());
  fp = fopen(filename.c_str(), "a");
  if (fp == nullptr)
    error->one(FLERR, "fix bondgran/fracture: cannot open file {}: {}", filename,
               utils::getsyserror());
  utils::logmesg(lmp,
                 "fix bondgran/fracture {}: removed {} event lines after restart step {} from {}\n",
                 id, dropped, step, filename);
}

/* ----------------------------------------------------------------------
   per-atom arrays
------------------------------------------------------------------------- */

void FixBondgranFracture::grow_arrays(int nmax)
{
  memory->grow(array, nmax, NCOLS, "bondgran/fracture:array");
  array_atom = array;
}

void FixBondgranFracture::copy_arrays(int i, int j, int /*delflag*/)
{
  for (int k = 0; k < NCOLS; k++) array[j][k] = array[i][k];
}

void FixBondgranFracture::set_arrays(int i)
{
  for (int k = 0; k < NCOLS; k++) array[i][k] = 0.0;
}

int FixBondgranFracture::pack_exchange(int i, double *buf)
{
  for (int k = 0; k < NCOLS; k++) buf[k] = array[i][k];
  return NCOLS;
}

int FixBondgranFracture::unpack_exchange(int nlocal, double *buf)
{
  for (int k = 0; k < NCOLS; k++) array[nlocal][k] = buf[k];
  return NCOLS;
}

// restart: the broken counts (intact counts and damage are refreshed at setup)
int FixBondgranFracture::pack_restart(int i, double *buf)
{
  buf[0] = 3;    // count first: other fixes skip past it
  buf[1] = array[i][COL_TENSILE];
  buf[2] = array[i][COL_SHEAR];
  return 3;
}

void FixBondgranFracture::unpack_restart(int nlocal, int nth)
{
  double **extra = atom->extra;
  int m = 0;
  for (int i = 0; i < nth; i++) m += static_cast<int>(extra[nlocal][m]);
  m++;
  array[nlocal][COL_INTACT] = 0.0;
  array[nlocal][COL_TENSILE] = extra[nlocal][m++];
  array[nlocal][COL_SHEAR] = extra[nlocal][m++];
  array[nlocal][COL_DAMAGE] = 0.0;
}

int FixBondgranFracture::size_restart(int /*nlocal*/)
{
  return 3;
}

int FixBondgranFracture::maxsize_restart()
{
  return 3;
}

/* ---------------------------------------------------------------------- */

double FixBondgranFracture::memory_usage()
{
  double bytes = (double) atom->nmax * NCOLS * sizeof(double);
  bytes += (double) (pending.capacity() + gathered.capacity()) * sizeof(BondgranEvent);
  bytes += (double) block.capacity();
  bytes += (double) (ae_mine.capacity() + ae_all.capacity()) * sizeof(BondGranAE::Rupture);
  bytes += (double) (ae_cmine.capacity() + ae_call.capacity()) * sizeof(PairBondgran::ContactForce);
  bytes += (double) (ae_flags.capacity() + ae_tagflag.capacity());
  return bytes;
}

/* ----------------------------------------------------------------------
   acoustic emission (keyword events): clustering and moment tensors of
   bondgran_ae.h. Every step the ruptures of the step are gathered on all
   ranks (one reduction of their count when nothing broke), clustered
   identically on all ranks, and while events are open the contact forces of
   their particles are gathered from all ranks and sampled.
------------------------------------------------------------------------- */

namespace {
// all ranks' items of a trivially copyable type, in rank order (collective: one
// MPI_Allgather of the sizes, one MPI_Allgatherv when there is anything)
template <typename T>
void allgather_items(const std::vector<T> &mine, std::vector<T> &all, std::vector<int> &counts,
                     std::vector<int> &displs, MPI_Comm world, int nprocs, Error *error)
{
  const bigint nbytes = (bigint) mine.size() * (bigint) sizeof(T);
  const int mybytes = nbytes > INT_MAX ? -1 : (int) nbytes;
  counts.resize(nprocs);
  displs.resize(nprocs);
  MPI_Allgather(&mybytes, 1, MPI_INT, counts.data(), 1, MPI_INT, world);
  bigint total = 0;
  bool too_many = false;
  for (int p = 0; p < nprocs; p++) {
    too_many = too_many || counts[p] < 0;
    total += counts[p];
  }
  if (too_many || total > INT_MAX)
    error->all(FLERR, "fix bondgran/fracture events: the data of one step are too many to gather");
  displs[0] = 0;
  for (int p = 1; p < nprocs; p++) displs[p] = displs[p - 1] + counts[p - 1];
  all.resize((size_t) total / sizeof(T));
  if (total > 0)
    MPI_Allgatherv(mine.data(), mybytes, MPI_BYTE, all.data(), counts.data(), displs.data(),
                   MPI_BYTE, world);
}
}    // namespace

BondGranAE::Box FixBondgranFracture::ae_box() const
{
  BondGranAE::Box box;
  const int per[3] = {domain->xperiodic, domain->yperiodic, domain->zperiodic};
  for (int k = 0; k < 3; k++) {
    box.len[k] = domain->prd[k];
    box.periodic[k] = per[k] != 0;
  }
  return box;
}

// the radius and window on first use (collective): radius 3 mean diameters of
// the group, window radius / Vs with Vs the uniform-strain shear-wave speed of
// the group's bonded assembly (bondgran_ae.h)
void FixBondgranFracture::ae_setup()
{
  if (ae) return;
  double radius = ae_radius, window = ae_window;
  std::string how_r = "given", how_w = "given";
  if (radius <= 0.0) {
    double loc[2] = {0.0, 0.0}, all[2];
    for (int i = 0; i < atom->nlocal; i++)
      if (atom->mask[i] & groupbit) {
        loc[0] += atom->radius[i];
        loc[1] += 1.0;
      }
    MPI_Allreduce(loc, all, 2, MPI_DOUBLE, MPI_SUM, world);
    if (all[1] <= 0.0) error->all(FLERR, "fix bondgran/fracture events: the group has no atoms");
    const double dmean = 2.0 * all[0] / all[1];
    radius = 3.0 * dmean;
    how_r = fmt::format("3 mean diameters of {:.6g}", dmean);
  }
  if (window <= 0.0) {
    const double loc = pair->bond_shear_stiffness_local(groupbit);
    double sum = 0.0;
    MPI_Allreduce(&loc, &sum, 1, MPI_DOUBLE, MPI_SUM, world);
    const double mass = group->mass(igroup);
    const double vs = BondGranAE::shear_wave_speed(sum, mass);
    if (!(vs > 0.0))
      error->all(FLERR,
                 "fix bondgran/fracture events: no intact bonds in group {} to compute the "
                 "shear-wave speed of the window from; give window T",
                 group->names[igroup]);
    window = radius / vs;
    how_w =
        fmt::format("radius / Vs, Vs = {:.6g} (uniform-strain estimate of the bonded group)", vs);
  }
  ae = std::make_unique<BondGranAE::Catalogue>(radius, window);
  if (comm->me == 0)
    utils::logmesg(lmp,
                   "fix bondgran/fracture {}: acoustic-emission events to {}: radius {:.6g} ({}), "
                   "window {:.6g} ({}), {:.3g} steps\n",
                   id, ae_filename, radius, how_r, window, how_w, window / update->dt);
}

void FixBondgranFracture::ae_step()
{
  if (!ae) ae_setup();
  const double now = step_time(update) + time_offset;
  const bigint step = update->ntimestep;
  ae_last_step = step;
  const BondGranAE::Box box = ae_box();

  ae_mine.clear();
  for (size_t k = ae_mark; k < pending.size(); k++) {
    const BondgranEvent &e = pending[k];
    BondGranAE::Rupture r;
    r.step = e.step;
    r.time = e.time;
    r.id1 = e.id1;
    r.id2 = e.id2;
    r.mode = (e.mode == BondGran::Break::SHEAR) ? 2 : 1;
    for (int d = 0; d < 3; d++) r.x[d] = e.x[d];
    ae_mine.push_back(r);
  }
  // (when nothing broke anywhere this is the step's only collective)
  allgather_items(ae_mine, ae_all, recvcounts, displs, world, comm->nprocs, error);
  const bool any_new = !ae_all.empty();

  if (!ae->open().empty()) {
    auto closed = ae->close_before(now);
    if (!closed.empty()) ae_close(std::move(closed), step);
  }
  if (!any_new && ae->open().empty()) return;

  if (any_new) {
    std::sort(ae_all.begin(), ae_all.end(),
              [](const BondGranAE::Rupture &a, const BondGranAE::Rupture &b) {
                if (a.id1 != b.id1) return a.id1 < b.id1;
                return a.id2 < b.id2;
              });
    for (const BondGranAE::Rupture &r : ae_all) ae->add(r, box);
  }

  // flag the local and ghost copies of the open events' particles (by tag:
  // no atom map needed)
  const int nall_atoms = atom->nlocal + atom->nghost;
  const tagint *tag = atom->tag;
  tagint tagmax = 0;
  for (int i = 0; i < nall_atoms; i++) tagmax = MAX(tagmax, tag[i]);
  // ae_tagflag: 1 for the tags of the events' particles (cleared after use)
  if (ae_tagflag.size() < (size_t) tagmax + 1) ae_tagflag.resize((size_t) tagmax + 1, 0);
  char *bytag = ae_tagflag.data();
  for (const BondGranAE::Event &e : ae->open())
    for (const auto &p : e.particles)
      if (p.first <= (BondGranAE::Tag) tagmax) bytag[p.first] = 1;
  ae_flags.resize((size_t) nall_atoms + 1);
  char *flag = ae_flags.data();
  for (int i = 0; i < nall_atoms; i++) flag[i] = bytag[tag[i]];
  for (const BondGranAE::Event &e : ae->open())
    for (const auto &p : e.particles)
      if (p.first <= (BondGranAE::Tag) tagmax) bytag[p.first] = 0;

  ae_cmine.clear();
  pair->contact_forces(flag, ae_cmine);
  allgather_items(ae_cmine, ae_call, recvcounts, displs, world, comm->nprocs, error);
  // an order independent of the decomposition (the catalogue's hashed sums
  // then run in one order whatever the ranks)
  std::sort(ae_call.begin(), ae_call.end(),
            [](const PairBondgran::ContactForce &a, const PairBondgran::ContactForce &b) {
              if (a.p != b.p) return a.p < b.p;
              return a.o < b.o;
            });
  ae_samples.resize(ae_call.size());
  for (size_t k = 0; k < ae_call.size(); k++) {
    BondGranAE::ContactSample &s = ae_samples[k];
    s.p = ae_call[k].p;
    s.o = ae_call[k].o;
    for (int d = 0; d < 3; d++) {
      s.f[d] = ae_call[k].f[d];
      s.c[d] = ae_call[k].c[d];
    }
  }
  ae->sample(step, now, ae_samples, box);
}

// write closed events to the catalogue (rank 0; the events are the same on all ranks)
void FixBondgranFracture::ae_close(std::vector<BondGranAE::Event> &&closed, bigint closing_step)
{
  ae_nevents += (bigint) closed.size();
  if (comm->me != 0 || ae_fp == nullptr || closed.empty()) return;
  const BondGranAE::Box box = ae_box();
  ae_block.clear();
  auto out = std::back_inserter(ae_block);
  for (const BondGranAE::Event &e : closed) {
    double xc[3];
    e.centroid(box, xc);
    // wrap the centroid into the box along periodic axes
    const int per[3] = {domain->xperiodic, domain->yperiodic, domain->zperiodic};
    for (int k = 0; k < 3; k++)
      if (per[k]) xc[k] -= domain->prd[k] * std::floor((xc[k] - domain->boxlo[k]) / domain->prd[k]);
    const BondGranAE::Tensor &m = e.m_max;
    const double m0 = e.m0_max;
    const double mw = BondGranAE::moment_magnitude(m0 * ae_units_nm);
    const BondGranAE::Decomposition dec = BondGranAE::decompose(m);
    const int n = (int) e.ruptures.size(), nt = e.ntensile();
    fmt::format_to(out,
                   "{} {:.12g} {:.10g} {:.10g} {:.10g} {:.6f} {:.8g} {:.8g} {:.8g} {:.8g} {:.8g} "
                   "{:.8g} {:.8g} {} {:.6g} {:.6g} {:.6f} {:.6f} {:.6f} {:.6g} {}\n",
                   e.step_first, e.t_first, xc[0], xc[1], xc[2], std::isfinite(mw) ? mw : -99.0, m0,
                   m.m[0][0], m.m[1][1], m.m[2][2], m.m[0][1], m.m[0][2], m.m[1][2], n,
                   (double) nt / n, (double) (n - nt) / n, dec.iso, dec.dc, dec.clvd,
                   e.t_last - e.t_first, closing_step);
  }
  if (fwrite(ae_block.data(), 1, ae_block.size(), ae_fp) != ae_block.size() || fflush(ae_fp) != 0)
    error->one(FLERR, "fix bondgran/fracture: error writing file {}: {}", ae_filename,
               utils::getsyserror());
}
