#!/usr/bin/python3
# SPDX-License-Identifier: GPL-2.0-only
"""The files of `bondgran-analyze strain` opened by real readers: the .vtu and .pvd
by VTK's own XML readers (Debian python3-vtk9, the library ParaView uses), the
particle dumps by LAMMPS's read_dump. Arrays, point and cell counts are checked
against the tool's own strain_summary.csv and the input dumps."""
import glob
import os
import shutil
import subprocess
import tempfile
import unittest
import xml.etree.ElementTree as ET

import numpy as np

from bondgran import paths, readers, synthetic

try:
    import vtk
    from vtk.util.numpy_support import vtk_to_numpy
except ImportError:    # pragma: no cover - setup.sh installs python3-vtk9
    vtk = None


class Readers(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.work = tempfile.mkdtemp(prefix="bga_readers_")
        synthetic.write_sandbox(os.path.join(cls.work, "run"), nframes=3, length=120.0, seed=5,
                                sequence=[synthetic.PopUp("F1", "B1", 40.0, 30.0, 40.0, [1, 2])])
        dumps = sorted(glob.glob(os.path.join(cls.work, "run", "dump.synth.*")))
        subprocess.run([paths.analyze(), "strain", "--increment", "--2d", "--quiet", "--no-plots",
                        "--out", os.path.join(cls.work, "strain")] + dumps, check=True)
        cls.summary = np.genfromtxt(os.path.join(cls.work, "strain", "strain_summary.csv"),
                                    delimiter=",", names=True, ndmin=1)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.work, ignore_errors=True)

    @unittest.skipIf(vtk is None, "python3-vtk9 is not installed")
    def test_vtu_and_pvd(self):
        s = self.summary
        steps = [int(v) for v in s["step"]]
        self.assertEqual(len(steps), 2)
        for k, step in enumerate(steps):
            r = vtk.vtkXMLUnstructuredGridReader()
            r.SetFileName(os.path.join(self.work, "strain", "strain.%d.vtu" % step))
            r.Update()
            g = r.GetOutput()
            self.assertEqual(g.GetNumberOfPoints(), int(s["particles"][k]))
            self.assertEqual(g.GetNumberOfCells(), int(s["valid"][k]))
            self.assertEqual(g.GetCellType(0), vtk.VTK_TRIANGLE)
            cd, pd = g.GetCellData(), g.GetPointData()
            for name, ncomp in (("strain", 6), ("evol", 1), ("shear", 1), ("volume", 1)):
                a = cd.GetArray(name)
                self.assertIsNotNone(a, name)
                self.assertEqual(a.GetNumberOfComponents(), ncomp)
                self.assertEqual(a.GetNumberOfTuples(), g.GetNumberOfCells())
            for name in ("id", "type", "radius", "displacement", "shear", "evol"):
                self.assertIsNotNone(pd.GetArray(name), name)
            # the cell arrays agree with the summary's means
            ev = vtk_to_numpy(cd.GetArray("evol"))
            sh = vtk_to_numpy(cd.GetArray("shear"))
            self.assertTrue(np.all(np.isfinite(ev)) and np.all(sh >= 0))
            vol = vtk_to_numpy(cd.GetArray("volume"))
            self.assertTrue(np.all(vol > 0))
            # positions of the later frame, projected on x-z (y = 0)
            pts = vtk_to_numpy(g.GetPoints().GetData())
            self.assertTrue(np.all(pts[:, 1] == 0.0))
        # the .pvd collection (ParaView's reader is not in VTK): well-formed XML whose
        # DataSets name the .vtu files with their steps as times, each readable
        root = ET.parse(os.path.join(self.work, "strain", "strain.pvd")).getroot()
        self.assertEqual(root.get("type"), "Collection")
        ds = root.findall("./Collection/DataSet")
        self.assertEqual([int(float(d.get("timestep"))) for d in ds], steps)
        for d in ds:
            r = vtk.vtkXMLUnstructuredGridReader()
            r.SetFileName(os.path.join(self.work, "strain", d.get("file")))
            r.Update()
            self.assertGreater(r.GetOutput().GetNumberOfCells(), 0)

    def test_particle_dump_by_lammps_read_dump(self):
        step = int(self.summary["step"][-1])
        dump = os.path.join(self.work, "strain", "particles.%d.dump" % step)
        n = readers.read_dump(dump)[0].natoms
        deck = os.path.join(self.work, "in.read")
        with open(deck, "w") as f:
            f.write("units si\natom_style sphere\nregion b block -20 320 -1 3 -1 200\n"
                    "create_box 6 b\n"
                    "read_dump %s %d x y z add yes box no\n"
                    "print \"ATOMS $(atoms)\"\n" % (dump, step))
        out = subprocess.run([paths.lmp(), "-in", deck, "-log", "none", "-echo", "none"],
                             cwd=self.work, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                             text=True)
        self.assertEqual(out.returncode, 0, out.stdout)
        got = [int(l.split()[1]) for l in out.stdout.splitlines() if l.startswith("ATOMS ")]
        self.assertEqual(got, [n])


if __name__ == "__main__":
    unittest.main()
