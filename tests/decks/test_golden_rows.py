"""The decks give the recorded thermo rows (tests/data/golden/, written by
tests/helpers/golden.py from the decks of d272220): every deck on the quick preset, both cells, 1 and 2 MPI ranks,
uninterrupted and killed after a checkpoint then resumed.

prepare.in (unchanged since) gives its rows to the printed digits. The lab decks run their test
path in fix tropdem/path since (issue 22), which computes the axial rate in full double
precision where the decks of d272220 computed it from equal-style variables, each of which
LAMMPS rounds to 15 significant digits where another formula refers to it (v_name): the rate
differs at round-off level (1e-15 relative; the periodic box's first length by one unit in the
last place), which a sheared packing amplifies, as it does the round-off of another MPI rank
count. So their rows are compared within BOUND times what a change of the rank count does to
the same records (np1 against np2, uninterrupted and resumed: each column's largest
difference), the end of the test within BOUND times the rank spread of the last step (at
least 10 steps). Measured 2026-12-22 on 16 cases (every deck and cell on 1 rank, uninterrupted
and resumed; the drained wall cell on 2): at most 2.6 times (drained, periodic, resumed:
sigma_xx), 1.4 in the wall cell; the wall cell's undrained rows are the recorded ones to the
printed digits for 21 of 25 rows (resumed: all 27), the oedometer's for 15 of 25."""
import pytest

from tests.helpers.golden import BOUNDED, cases, deviation, exact_rows, golden_file, rank_spread, run_case

BOUND = 5


def project(rows, header):
    """``rows`` (a header line, then rows; '#' lines start a new section with its own header)
    with only the columns of ``header``, in its order."""
    keep, out, names = header.lstrip("#").split(), [], None
    for r in rows:
        if r.startswith("#"):
            names = r.lstrip("#").split()
            out.append("# " + " ".join(keep) if r.startswith("# ") else "#" + " ".join(keep))
            continue
        w = dict(zip(names, r.split()))
        out.append(" ".join(w[c] for c in keep))
    return out


@pytest.fixture(scope="module")
def work(tmp_path_factory):
    return tmp_path_factory.mktemp("golden")


def test_every_case_is_recorded():
    missing = [c for c in cases() if not golden_file(c).is_file()]
    assert not missing, f"not recorded (python -m tests.helpers.golden write): {missing}"


def test_the_bound_can_fail():
    """The comparison below catches a change: the drained wall-cell rows with q 10 % higher
    (sigma_zz with it) exceed BOUND times the rank spread, and are not the recorded ones."""
    want = golden_file("triaxial_drained.walls.np1").read_text().splitlines()
    names = want[0].lstrip("#").split()
    iq, iz = names.index("q"), names.index("szz")
    got = [want[0]]
    for row in want[1:]:
        w = row.split()
        dq = 0.1 * float(w[iq])
        w[iq], w[iz] = f"{float(w[iq]) + dq:.10g}", f"{float(w[iz]) + dq:.10g}"
        got.append(" ".join(w))
    spread, _ = rank_spread("triaxial_drained.walls.np1")
    dev = deviation(got, want)
    assert dev["q"] > BOUND * spread["q"] and dev["szz"] > BOUND * spread["szz"]
    assert dev["p"] == 0 and exact_rows(want, want) == len(want) - 1
    assert exact_rows(got, want) < len(want) - 1


@pytest.mark.slow
@pytest.mark.parametrize("case", cases())
def test_deck_gives_the_recorded_rows(work, case):
    want = golden_file(case).read_text().splitlines()
    got = run_case(case, work)
    # the recorded columns, by name (columns added since are not compared)
    missing = set(want[0].lstrip("#").split()) - set(got[0].lstrip("#").split())
    assert not missing, f"recorded columns gone: {sorted(missing)}"
    if case.startswith("prepare."):
        # to the printed digits, every row of every run section
        assert project(got, want[0]) == want
        return
    spread, end_spread = rank_spread(case)
    dev = deviation(got, want)
    worse = {c: (dev[c], BOUND * spread[c]) for c in BOUNDED
             if dev[c] > BOUND * spread[c] + 1e-12}
    assert not worse, f"beyond {BOUND} times the rank spread (got, bound): {worse}"
    end_got, end_want = int(got[-1].split()[0]), int(want[-1].split()[0])
    assert abs(end_got - end_want) <= max(10, BOUND * end_spread), (end_got, end_want)
