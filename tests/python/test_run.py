#!/usr/bin/python3
# BONDGRAN - bondgran.run and bondgran.paths: a small bonded block run through
# lmp_bondgran and in this process through Debian's lammps module gives the same
# numbers to the bit (one code, one library: the launcher and the module both run
# liblammps with libbondgran's styles); the same block under mpirun; a failing
# deck; the environment variables of bondgran.paths; every script of the tree
# finds the package from any directory.
# SPDX-License-Identifier: GPL-2.0-only
import os
import subprocess
import tempfile
import unittest

from bondgran import paths, readers, run

# 4 x 4 x 4 spheres in a periodic box bonded to their lattice neighbours (3 bonds
# per sphere, 192), shaken apart by velocities in [-V, V] (a -var): at V = 5 m/s the
# amplitude V / sqrt(kn/m) ~ 5 / 670 m is beyond the rupture opening t pi R / E = 2.8 mm
DECK = """units si
atom_style sphere
atom_modify map array
boundary p p p
comm_modify vel yes
lattice sc 2.06
region box block 0 4 0 4 0 4
create_box 1 box
create_atoms 1 box
variable h atom sin(id*12.9898)*43758.5453
variable d atom 1.96+0.08*(v_h-floor(v_h))
set group all diameter v_d
set group all density 2650
pair_style bondgran
pair_coeff * * 5e9 0.333 4.5e6 5e6 18 10
neighbor 0.1 bin
bondgran/create all gamma 1.1
variable hx atom sin(id*78.233)*43758.5453
variable hy atom sin(id*37.719)*24634.6345
variable hz atom sin(id*93.989)*17563.1879
variable vx atom ${V}*2.0*(v_hx-floor(v_hx)-0.5)
variable vy atom ${V}*2.0*(v_hy-floor(v_hy)-0.5)
variable vz atom ${V}*2.0*(v_hz-floor(v_hz)-0.5)
velocity all set v_vx v_vy v_vz
fix 1 all nve/sphere
fix 2 all damping/cundall 0.1 0.1
fix fr all bondgran/fracture 10 frac.txt
timestep 1e-4
thermo_style custom step pe ke f_fr[1] f_fr[4]
thermo_modify format float %.17g
thermo 20
dump d all custom 100 out.dump id x y z vx vy vz
dump_modify d sort id format float %.17g
run 200
"""
NBONDS = 192


class Runs(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.dirs = {k: run.workdir("run-" + k) for k in ("lmp", "py", "mpi")}
        for d in cls.dirs.values():
            with open(os.path.join(d, "in.block"), "w") as f:
                f.write(DECK)
        var = {"V": 5.0}
        cls.lmp = run.run("in.block", cwd=cls.dirs["lmp"], variables=var)
        cls.py = run.run_python("in.block", cwd=cls.dirs["py"], variables=var)
        cls.mpi = run.run("in.block", cwd=cls.dirs["mpi"], variables=var, np=2, screen=False)

    @classmethod
    def tearDownClass(cls):
        for d in cls.dirs.values():
            run.cleanup(d)

    def test_results(self):
        for r in (self.lmp, self.py, self.mpi):
            self.assertTrue(r.ok, r.text()[-2000:] + r.err[-2000:])
            self.assertGreater(r.wall, 0.0)
            self.assertTrue(os.path.exists(r.log_path), r.log_path)
            self.assertIn("bondgran/create: %d bonds created" % NBONDS, r.log)
            th = r.thermo()
            self.assertEqual(th["Step"].tolist(), list(range(0, 201, 20)))
            self.assertEqual(th["f_fr[1]"][-1] + th["f_fr[4]"][-1], NBONDS)
            lp = r.loops()[-1]
            self.assertEqual((lp["steps"], lp["atoms"]), (200, 64))
        self.assertEqual(self.lmp.cmd[:3], [paths.lmp(), "-in", "in.block"])
        self.assertEqual(self.mpi.loops()[-1]["procs"], 2)
        self.assertEqual(self.mpi.out, "")          # -screen none: thermo from the log

    def test_launcher_and_module_agree(self):
        a, b = self.lmp.thermo(), self.py.thermo()
        self.assertEqual(list(a), list(b))
        for c in a:
            self.assertEqual(a[c].tolist(), b[c].tolist(), c)
        with open(os.path.join(self.dirs["lmp"], "out.dump")) as f, \
                open(os.path.join(self.dirs["py"], "out.dump")) as g:
            self.assertEqual(f.read(), g.read())
        with open(os.path.join(self.dirs["lmp"], "frac.txt")) as f, \
                open(os.path.join(self.dirs["py"], "frac.txt")) as g:
            self.assertEqual(f.read(), g.read())

    def test_the_run_did_something(self):
        frames = readers.read_dump(os.path.join(self.dirs["lmp"], "out.dump"))
        self.assertEqual([f.step for f in frames], [0, 100, 200])
        moved = max(abs(a - b) for a, b in zip(frames[0]["x"], frames[-1]["x"]))
        self.assertGreater(moved, 0.0)
        self.assertGreater(self.lmp.thermo()["f_fr[1]"][-1], 0.0)      # bonds broke
        self.assertGreater(readers.read_fracture_log(os.path.join(self.dirs["lmp"], "frac.txt"))
                           .nrows, 0)

    def test_error(self):
        r = run.run_text("units si\natom_style sphere\npair_style bondgran\n", name="run-err")
        self.addCleanup(run.cleanup, r.cwd)
        self.assertNotEqual(r.rc, 0)
        self.assertFalse(r.ok)
        self.assertRegex(r.error_message(), r"^ERROR")
        with self.assertRaises(RuntimeError):
            r.check()

    def test_command(self):
        cmd = run.command("in.x", np=3, variables={"a": 1, "b": "s"}, args=["-sf", "opt"],
                          log=None, screen=False, lmp="LMP", nice=7)
        self.assertEqual(cmd, ["nice", "-n", "7", "mpirun", "-np", "3", "--oversubscribe",
                               "--allow-run-as-root", "LMP", "-in", "in.x", "-echo", "none",
                               "-screen", "none", "-log", "none", "-var", "a", "1", "-var", "b",
                               "s", "-sf", "opt"])


class Paths(unittest.TestCase):
    NAMES = ("BONDGRAN_SOURCE", "BONDGRAN_BUILD", "BONDGRAN_LMP", "BONDGRAN_ANALYZE",
             "BONDGRAN_LIBRARY", "BONDGRAN_PLUGIN")

    def setUp(self):
        saved = {k: os.environ.get(k) for k in self.NAMES}

        def restore():
            for k, v in saved.items():
                if v is None:
                    os.environ.pop(k, None)
                else:
                    os.environ[k] = v
        self.addCleanup(restore)
        for k in self.NAMES:
            os.environ.pop(k, None)

    def test_defaults(self):
        src = os.path.normpath(os.path.join(paths.__file__, "..", "..", ".."))
        self.assertEqual(paths.source(), src)
        self.assertEqual(paths.source("tests", "python"), os.path.join(src, "tests", "python"))
        self.assertEqual(paths.build(), os.path.join(src, "build"))
        self.assertEqual(paths.lmp(), os.path.join(src, "build", "lmp_bondgran"))
        self.assertEqual(paths.analyze(), os.path.join(src, "build", "bondgran-analyze"))
        self.assertEqual(paths.plugin(), "")

    def test_environment(self):
        os.environ["BONDGRAN_SOURCE"] = "/s"
        self.assertEqual(paths.build("x"), "/s/build/x")
        os.environ["BONDGRAN_BUILD"] = "/b"
        self.assertEqual((paths.lmp(), paths.analyze()), ("/b/lmp_bondgran", "/b/bondgran-analyze"))
        self.assertEqual(paths.library(), "libbondgran.so")     # /b has none
        os.environ.update(BONDGRAN_LMP="/l/lmp", BONDGRAN_ANALYZE="/a/bga",
                          BONDGRAN_LIBRARY="/lib/x.so", BONDGRAN_PLUGIN="/p.so")
        self.assertEqual((paths.lmp(), paths.analyze(), paths.library(), paths.plugin()),
                         ("/l/lmp", "/a/bga", "/lib/x.so", "/p.so"))
        self.assertEqual(run.deck_text("run 0\n"), "plugin load /p.so\nrun 0\n")


class Scripts(unittest.TestCase):
    """Every Python script of the tree imports the package and answers --help from
    a directory outside the tree (no script finds its imports by its own path)."""
    SCRIPTS = ["bench/pair/bench_pair.py", "bench/features/bench_features.py",
               "bench/fracture/bench.py", "bench/walls/bench_walls.py", "bench/bpm/bench_bpm.py",
               "bench/yade/bench_yade.py", "bench/yade/triaxial/run_triax.py",
               "bench/yade/triaxial/compare_triax.py", "bench/stability/run_stability.py",
               "bench/stability/estimate_sweep.py", "bench/pareto/run_pareto.py",
               "bench/summarize.py", "inputs/triaxial/analyze_triaxial.py",
               "inputs/sandbox/plot_sandbox.py"]

    def test_help(self):
        with tempfile.TemporaryDirectory() as d:
            for s in self.SCRIPTS:
                p = subprocess.run(["/usr/bin/python3", paths.source(s), "--help"], cwd=d,
                                   capture_output=True, text=True, timeout=120)
                self.assertEqual(p.returncode, 0, f"{s}:\n{p.stdout[-1500:]}{p.stderr[-1500:]}")
                self.assertRegex(p.stdout, r"(?i)usage", s)


if __name__ == "__main__":
    unittest.main(verbosity=2)
