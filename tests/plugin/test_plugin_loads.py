"""The wheel's lmp must really load the plugin: a failed load only prints a line and exits 0."""
from tests.helpers.lmprun import run_lmp, wheel_only


def test_styles_are_registered(tmp_path):
    proc = run_lmp("plugin list\n", tmp_path)
    out = proc.stdout
    for style in ("pair style plugin granular/tropdem",
                  "compute style plugin contact/phases",
                  "compute style plugin tropdem/stress",
                  "fix style plugin TROPDEM/MEMORY",
                  "fix style plugin TROPDEM/REGISTRY",
                  "fix style plugin tropdem/stop"):
        assert style in out, f"{style!r} missing from 'plugin list':\n{out}"
    # one build only: a second tropdemplugin.so on the plugin path (e.g. the wheel's, built for
    # another LAMMPS) would replace the styles with an ABI-mismatched build. (The same folder
    # twice is harmless: importing the wheel's `lammps` module in this process already put it
    # on LAMMPS_PLUGIN_PATH, and the wheel's launcher adds it again; dlopen returns the same.)
    dirs = {ln.split(" from ", 1)[1] for ln in out.splitlines() if ln.startswith("Loaded ")}
    assert len(dirs) == 1, dirs


def test_commands_are_registered_and_survive_clear(tmp_path):
    """The plugin's commands go straight into LAMMPS' command map (not the plugin list, which
    LAMMPS restores after `clear` with an 'Overriding built-in command style' warning each)."""
    proc = run_lmp("info styles command\nclear\ninfo styles command\n", tmp_path)
    out = proc.stdout
    assert "WARNING" not in out
    for name in ("contact_registry", "tropdem_packing", "tropdem_json", "tropdem_deck"):
        assert out.count(name) == 2, name


def test_pair_style_is_usable(tmp_path):
    proc = run_lmp("""
units si
atom_style sphere
atom_modify map array
region box block -1 1 -1 1 -1 1
create_box 1 box
pair_style granular/tropdem
pair_coeff * *
info styles pair
""", tmp_path)
    assert "granular/tropdem" in proc.stdout


def _print_with_cores(tmp_path, nprocs, cores):
    """`print` on nprocs ranks confined to the given CPUs (the affinity mpirun's ranks inherit)."""
    import os
    import subprocess
    from tests.helpers.lmprun import BIN
    from tropdem_plugin.launch import lammps_command
    (tmp_path / "in.p").write_text("print done\n")
    cmd = lammps_command(["-in", "in.p", "-log", "none", "-nocite"], nprocs, bin_dir=BIN)
    env = {k: v for k, v in os.environ.items() if not k.startswith("MPIR_CVAR_CH4_PROGRESS")}
    proc = subprocess.run(cmd, cwd=tmp_path, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                          text=True, timeout=120, env=dict(env, OMP_NUM_THREADS="1"),
                          preexec_fn=lambda: os.sched_setaffinity(0, cores))
    assert proc.returncode == 0, proc.stdout
    return [ln for ln in proc.stdout.splitlines() if ln.startswith("WARNING: tropdem:")]


@wheel_only("MPICH (the warning names MPICH's setting; the test runs the wheel's mpirun)")
def test_oversubscription_warning(tmp_path):
    """More ranks on the node than the cores they may use: one warning (from rank 0) naming
    both numbers and the MPICH setting; as many ranks as cores: none."""
    import os
    one = {min(os.sched_getaffinity(0))}
    warned = _print_with_cores(tmp_path, 2, one)
    assert len(warned) == 1, warned
    assert "2 MPI ranks on a node with 1 cores" in warned[0]
    assert "MPIR_CVAR_CH4_PROGRESS_THROTTLE=1" in warned[0]
    assert _print_with_cores(tmp_path, 1, one) == []
