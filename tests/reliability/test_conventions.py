#!/usr/bin/python3
# BONDGRAN reliability: LAMMPS and Python conventions (clear, register's
# argument, hybrid, run_style respa, fix nve, two fracture fixes on one file).
# SPDX-License-Identifier: GPL-2.0-only
import math
import os
import subprocess
import textwrap
import unittest

from bondgran import paths
from bondgran.run import cleanup, run_text, workdir

# two bonded spheres pulled apart by a constant force F on one of them, the
# other held: the bond (kn = E R for equal spheres of radius R) stretches to
# F / kn, or breaks if F > t A = t pi R^2. A sweep over E and F with `clear`
# between the cases, all in one process.
R, D0, T = 1.0, 2.01, 4.5e6
CASE = """clear
units si
atom_style sphere
atom_modify map array
boundary f f f
comm_modify vel yes
region box block -5 5 -5 5 -5 5
create_box 1 box
create_atoms 1 single 0 0 0
create_atoms 1 single {d0} 0 0
set atom * diameter {dia}
set atom * density 2650
pair_style bondgran
pair_coeff * * ${{E}} 0.333 {t} 5e6 18 10
bondgran/create all gamma 1.01
group a id 1
group b id 2
fix hold a setforce 0 0 0
fix pull b addforce ${{F}} 0 0
fix integ b nve/sphere
fix damp b damping/cundall 0.7 0.7
fix fr all bondgran/fracture 100 ev_${{E}}_${{F}}.txt
timestep 2e-5
thermo 0
run 4000
variable dx equal x[2]-{d0}
print "CASE E ${{E}} F ${{F}} dx $(v_dx:%.10e) broken $(f_fr[1])"
""".format(d0=D0, dia=2 * R, t=T)

SWEEP = [(5e9, 1e6), (1e10, 1e6), (5e9, 2 * T * math.pi * R * R)]


def expected(E, F):
    kn = E * R
    broken = F > T * math.pi * R * R
    return broken, (None if broken else F / kn)


class Clear(unittest.TestCase):
    def check_cases(self, out):
        got = []
        for ln in out.splitlines():
            if ln.startswith("CASE "):
                p = ln.split()
                got.append((float(p[2]), float(p[4]), float(p[6]), int(float(p[8]))))
        self.assertEqual(len(got), len(SWEEP), out[-3000:])
        for (E, F), (E2, F2, dx, nbroken) in zip(SWEEP, got):
            self.assertTrue(math.isclose(E, E2, rel_tol=1e-6) and math.isclose(F, F2, rel_tol=1e-6))
            broken, stretch = expected(E, F)
            self.assertEqual(nbroken, 1 if broken else 0, (E, F))
            if not broken:
                # static stretch F/kn reached under heavy damping to 1e-3
                self.assertTrue(math.isclose(dx, stretch, rel_tol=1e-3), (E, F, dx, stretch))

    def test_sweep_lmp_bondgran(self):
        deck = ("variable E index " + " ".join(str(e) for e, f in SWEEP) + "\n"
                "variable F index " + " ".join(str(f) for e, f in SWEEP) + "\n"
                "label loop\n" + CASE + "next E\nnext F\njump SELF loop\n")
        r = run_text(deck, name="clear-lmp")
        self.assertEqual(r.rc, 0, r.out[-3000:])
        self.assertNotIn("Unrecognized", r.out)
        self.assertEqual(r.out.count("BONDGRAN styles registered again after clear"), len(SWEEP))
        self.check_cases(r.out)
        cleanup(r.cwd)

    def python(self, code, name):
        cwd = workdir(name)
        env = dict(os.environ)
        env["PYTHONPATH"] = paths.source("python") + os.pathsep + env.get(
            "PYTHONPATH", "")
        env["BONDGRAN_LIBRARY"] = paths.build("libbondgran.so")
        p = subprocess.run(["/usr/bin/python3", "-c", textwrap.dedent(code)], cwd=cwd, env=env,
                           capture_output=True, text=True, timeout=300)
        self.addCleanup(cleanup, cwd)
        return p

    def test_sweep_python(self):
        code = f"""
        from lammps import lammps
        import bondgran
        lmp = lammps(cmdargs=["-log", "none", "-echo", "none"])
        bondgran.register(lmp)
        case = {CASE!r}
        for E, F in {SWEEP!r}:
            lmp.command(f"variable E delete")
            lmp.command(f"variable F delete")
            lmp.command(f"variable E equal {{E}}")
            lmp.command(f"variable F equal {{F}}")
            lmp.commands_string(case)
        # a clear inside a file run by lmp.file() too
        with open("in.sub", "w") as f:
            f.write("variable E delete\\nvariable F delete\\n"
                    "variable E equal 5e9\\nvariable F equal 1e6\\n" + case)
        lmp.file("in.sub")
        lmp.close()
        """
        p = self.python(code, "clear-py")
        self.assertEqual(p.returncode, 0, p.stdout[-3000:] + p.stderr[-3000:])
        out = p.stdout
        self.assertNotIn("Unrecognized", out + p.stderr)
        cases = [ln for ln in out.splitlines() if ln.startswith("CASE ")]
        self.assertEqual(len(cases), len(SWEEP) + 1)
        self.check_cases("\n".join(cases[:len(SWEEP)]))
        self.assertEqual(cases[-1].split()[1:5], cases[0].split()[1:5])
        self.assertEqual(cases[-1], cases[0])      # same case, same process: same result


class Register(unittest.TestCase):
    def run_py(self, code):
        env = dict(os.environ)
        env["PYTHONPATH"] = paths.source("python") + os.pathsep + env.get(
            "PYTHONPATH", "")
        env["BONDGRAN_LIBRARY"] = paths.build("libbondgran.so")
        return subprocess.run(["/usr/bin/python3", "-c", textwrap.dedent(code)], env=env,
                              capture_output=True, text=True, timeout=120)

    def test_bad_arguments_raise(self):
        code = """
        import ctypes, bondgran
        from lammps import lammps
        for bad in (12345, None, "lmp", ctypes.c_void_p(12345), ctypes.c_void_p(None)):
            try:
                bondgran.register(bad)
            except (TypeError, ValueError) as exc:
                print("REFUSED", type(exc).__name__, exc)
            else:
                print("ACCEPTED", bad)
        lmp = lammps(cmdargs=["-log", "none", "-screen", "none"])
        bondgran.register(lmp)            # the object
        bondgran.register(lmp.lmp)        # its handle
        print("HAS", lmp.has_style("pair", "bondgran"))
        lmp.close()
        try:
            bondgran.register(lmp)
        except ValueError as exc:
            print("REFUSED closed", exc)
        print("DONE")
        """
        p = self.run_py(code)
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        self.assertEqual(p.stdout.count("REFUSED"), 6, p.stdout)
        self.assertNotIn("ACCEPTED", p.stdout)
        self.assertIn("expects a lammps.lammps object or its handle", p.stdout)
        self.assertIn("not the handle of an open lammps instance", p.stdout)
        self.assertIn("REFUSED closed", p.stdout)
        self.assertIn("DONE", p.stdout)
        self.assertIn("HAS True", p.stdout)


BASE = """units si
atom_style sphere
boundary f f f
comm_modify vel yes
region box block -5 5 -5 5 -5 5
create_box 1 box
create_atoms 1 single 0 0 0
create_atoms 1 single 2.01 0 0
set atom * diameter 2.0
set atom * density 2650
"""
PAIR = "pair_style bondgran\npair_coeff * * 5e9 0.333 4.5e6 5e6 18 10\nbondgran/create all gamma 1.01\n"


class Conventions(unittest.TestCase):
    def error_of(self, deck, name):
        r = run_text(deck, name=name)
        self.addCleanup(cleanup, r.cwd)
        self.assertGreater(r.rc, 0, r.out[-2000:])
        return r.error_message()

    def test_hybrid_twice(self):
        msg = self.error_of(BASE + "pair_style hybrid bondgran bondgran\n", "conv-hybrid")
        self.assertIn("bondgran may appear only once", msg)
        self.assertIn("pair_style hybrid", msg)

    def test_respa_refused(self):
        msg = self.error_of(BASE + PAIR + "fix 1 all nve/sphere\nrun_style respa 2 2\nrun 1\n",
                            "conv-respa")
        self.assertIn("does not support run_style respa", msg)

    def test_fix_nve_warned(self):
        r = run_text(BASE + PAIR + "fix 1 all nve\ntimestep 1e-5\nrun 1\nrun 1\n",
                           name="conv-nve")
        self.addCleanup(cleanup, r.cwd)
        self.assertEqual(r.rc, 0, r.out[-2000:])
        self.assertEqual(r.out.count("WARNING: Pair bondgran: fix 1 (nve) integrates the "
                                     "translation only"), 1)      # once, not every run
        r2 = run_text(BASE + PAIR + "fix 1 all nve/sphere\ntimestep 1e-5\nrun 1\n",
                            name="conv-nvesphere")
        self.addCleanup(cleanup, r2.cwd)
        self.assertEqual(r2.rc, 0)
        self.assertNotIn("integrates the translation only", r2.out)

    def test_two_fracture_fixes_one_file(self):
        msg = self.error_of(BASE + PAIR + "fix a all bondgran/fracture 10 ev.txt\n"
                            "fix b all bondgran/fracture 10 ./ev.txt\n", "conv-twofix")
        self.assertIn("file ./ev.txt is already written by fix a", msg)
        # two files, or the same fix redefined: fine
        r = run_text(BASE + PAIR + "fix a all bondgran/fracture 10 ev.txt\n"
                           "fix b all bondgran/fracture 10 ev2.txt\n"
                           "fix a all bondgran/fracture 20 ev.txt\nrun 0\n", name="conv-twofix-ok")
        self.addCleanup(cleanup, r.cwd)
        self.assertEqual(r.rc, 0, r.out[-2000:])


if __name__ == "__main__":
    unittest.main(verbosity=2)
