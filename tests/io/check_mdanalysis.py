#!/usr/bin/python3
"""Opens H5MD files written by edbd's H5mdWriter with MDAnalysis (Debian's python3-mdanalysis).

usage: check_mdanalysis.py TEST_IO SAMPLE.h5md
Runs TEST_IO's sample writer (EDBD_H5MD_SAMPLE=SAMPLE.h5md), then checks n_frames, positions, box
and time of SAMPLE.h5md (reduced units, convert_units=False) and SAMPLE.units.h5md (nm/ps units,
MDAnalysis's default convert_units=True, so lengths come back in Angstrom), and that h5py reads
every dataset of them, checksummed (Fletcher-32), and SAMPLE.overdamped.h5md with the NaN kinetic
energies of dynamics.method = brownian-dynamics. Exit 77 = skipped.
"""
import os
import subprocess
import sys
import warnings

try:
    import numpy as np
    import h5py  # noqa: F401  (MDAnalysis's H5MD reader needs it)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        import MDAnalysis as mda
except ImportError as error:
    print(f"skipped: {error}")
    sys.exit(77)

test_io, sample = sys.argv[1], sys.argv[2]
units_sample = os.path.splitext(sample)[0] + ".units.h5md"
overdamped_sample = os.path.splitext(sample)[0] + ".overdamped.h5md"
for p in (sample, units_sample, overdamped_sample):
    if os.path.exists(p):
        os.remove(p)
subprocess.run([test_io, "io: sample H5MD trajectory for MDAnalysis"],
               env=dict(os.environ, EDBD_H5MD_SAMPLE=sample), check=True, stdout=subprocess.DEVNULL)

N, F = 5, 3


def expected_positions(f):
    return np.array([[0.5 + i % 9, 1.0 + 0.25 * f, 2.0 + 1.0 / 3.0] for i in range(N)])


def check(path, scale, **kwargs):
    if kwargs:
        # MDAnalysis 2.4 passes reader keywords on to H5MDReader.parse_n_atoms, which rejects them,
        # so a file without units is loaded onto an empty Universe instead of Universe(path, ...).
        u = mda.Universe.empty(N, trajectory=False)
        u.load_new(path, format="H5MD", **kwargs)
    else:
        u = mda.Universe(path)
    assert u.atoms.n_atoms == N, u.atoms.n_atoms
    assert u.trajectory.n_frames == F, u.trajectory.n_frames
    for f, ts in enumerate(u.trajectory):
        L = 10.0 + f
        assert np.allclose(ts.positions, scale * expected_positions(f), rtol=1e-6), ts.positions
        assert np.allclose(ts.dimensions, [scale * L] * 3 + [90.0] * 3), ts.dimensions
        assert abs(ts.time - 0.5 * f) < 1e-9, ts.time
        assert ts.has_velocities
        assert abs(ts.data["compressibility_factor"] - (3.0 + 0.1 * f)) < 1e-12, ts.data
        assert ts.data["step"] == 100 * f, ts.data
    print(f"{path}: {u.trajectory.n_frames} frames of {u.atoms.n_atoms} atoms read by MDAnalysis {mda.__version__}")


check(sample, 1.0, convert_units=False)
check(units_sample, 10.0)  # nm -> Angstrom


def check_h5py(path):
    """Every dataset reads with h5py; every array (not scalars or strings) has the Fletcher-32 filter."""
    arrays = []

    def visit(name, obj):
        if isinstance(obj, h5py.Dataset):
            obj[()]
            if obj.shape and obj.dtype.kind in "fiu":
                arrays.append(name)
                assert obj.fletcher32, f"{path}: {name} has no Fletcher-32 checksum"

    with h5py.File(path, "r") as f:
        f.visititems(visit)
    assert "particles/trajectory/position/value" in arrays, arrays
    print(f"{path}: {len(arrays)} checksummed arrays read by h5py {h5py.__version__}")


for p in (sample, units_sample, overdamped_sample):
    check_h5py(p)

# The overdamped sample: the NaN observables read as NaN (h5py and MDAnalysis), the rest as written.
with h5py.File(overdamped_sample, "r") as f:
    e_tr = f["observables/translational_kinetic_energy/value"][()]
    e_rot = f["observables/rotational_kinetic_energy/value"][()]
    z = f["observables/compressibility_factor/value"][()]
    assert np.isnan(e_tr).all() and np.isnan(e_rot).all(), (e_tr, e_rot)
    assert np.isnan(z[0]) and np.allclose(z[1:], [3.1, 3.2]), z
u = mda.Universe.empty(N, trajectory=False)
u.load_new(overdamped_sample, format="H5MD", convert_units=False)
assert u.trajectory.n_frames == F
for f, ts in enumerate(u.trajectory):
    assert np.isnan(ts.data["translational_kinetic_energy"]), ts.data
    assert np.allclose(ts.positions, expected_positions(f), rtol=1e-6), ts.positions
print(f"{overdamped_sample}: NaN kinetic energies read by h5py and MDAnalysis")
