"""C++ errors become Python exceptions with the same message; nothing aborts the interpreter."""
import subprocess
import sys

import numpy as np
import pytest

import undulate


def test_wrongly_shaped_points_name_the_expected_shape():
    with pytest.raises(ValueError, match=r"expected an array of shape \(frames, points, 2\), got shape \(10, 5\)"):
        undulate.analyze(np.zeros((10, 5)), fps=10)
    with pytest.raises(ValueError, match=r"\(frames, points, 2\)"):
        undulate.analyze(np.zeros((10, 5, 3)), fps=10)
    # the compiled core checks too
    with pytest.raises(ValueError, match=r"\(frames, points, 2\), got shape \(4, 3\)"):
        undulate._core.analyze_arrays(np.zeros((4, 3)))
    with pytest.raises(ValueError, match=r"likelihood: expected an array of shape \(10, 5\)"):
        undulate.analyze(np.zeros((10, 5, 2)), fps=10, likelihood=np.ones((10, 4)))


def test_input_error_is_value_error_with_the_library_message():
    with pytest.raises(ValueError, match="no-such-model: no such model file or preset"):
        undulate.Model.load("no-such-model")
    with pytest.raises(ValueError, match=r"gait circle:r=-1: r: must be > 0"):
        undulate.Gait.parse("circle:r=-1")
    with pytest.raises(ValueError, match="frame rate: not given or zero"):
        undulate.analyze(np.zeros((10, 5, 2)))
    with pytest.raises(ValueError, match="drag_ratio"):
        undulate.Model.preset("purcell-viscous", substrate={"drag_ratio": -1})


def test_library_messages_name_parameters_never_cli_flags():
    # The library speaks of overrides, not of the CLI's --set (the CLI renames its own).
    cases = [
        (lambda: undulate.Model.preset("purcell-viscous", set=["garbage"]),
         "override garbage: expected key.path=value"),
        (lambda: undulate.Model.preset("purcell-viscous", substrate={"drag_ratio": -1}),
         "override substrate.drag_ratio=-1: substrate.drag_ratio: must be > 0, got -1"),
        (lambda: undulate.Model.load("serpenoid-coulomb", substrate={"c_f": 0.3}),
         "(to switch laws, an override substrate.law=coulomb drops the other law's coefficients)"),
        (lambda: undulate.Model.from_toml("name = 'm'\n", set={"body.elements": 1}),
         "override body.elements=1: body.elements: must be >= 2"),
        (lambda: undulate.analyze(np.zeros((10, 5, 2)), set={"tracks.fps": -1}),
         "override tracks.fps=-1: tracks.fps: must be >= 0"),
    ]
    for call, message in cases:
        with pytest.raises(ValueError) as caught:
            call()
        assert message in str(caught.value)
        assert "--" not in str(caught.value)


def test_computation_error_is_runtime_error():
    model = undulate.Model.preset("serpenoid-granular", solver={"max_iterations": 1})
    with pytest.raises(RuntimeError, match="shape"):
        model.connection([3.0, 1.0])


# Each of these aborted the process (UNDULATE_ASSERT) before the library threw instead.
def test_field_grid_of_one_point_raises_instead_of_aborting():
    model = undulate.Model.preset("purcell-viscous")
    with pytest.raises(ValueError, match="at least 2 points per axis, got 1 x 1"):
        model.field(1)


def test_shape_of_the_wrong_dimension_raises_instead_of_aborting():
    model = undulate.Model.preset("purcell-viscous")
    with pytest.raises(ValueError, match="shape r has 3 coordinates, the body has 2"):
        model.connection([0.0, 0.0, 0.0])
    with pytest.raises(ValueError, match="shape r has 1 coordinates, the body has 2"):
        model.body_velocity([0.0], [1.0])
    with pytest.raises(ValueError, match="Fourier gait: the coefficients' shapes disagree"):
        undulate._core.Gait(np.zeros(2), np.zeros((3, 1)), np.zeros((2, 1)), "bad")


def test_a_bad_argument_does_not_kill_the_interpreter():
    # in a child interpreter, so that an abort would show as a signal, not kill pytest
    code = ("import undulate\n"
            "m = undulate.Model.preset('purcell-viscous')\n"
            "try:\n    m.field(1)\nexcept ValueError as e:\n    print('ValueError', e)\n"
            "try:\n    m.connection([0, 0, 0])\nexcept ValueError as e:\n    print('ValueError', e)\n")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert done.stdout.count("ValueError") == 2


def test_ctrl_c_interrupts_a_field():
    # SIGINT to a child computing a large field: KeyboardInterrupt, long before it would finish
    code = ("import sys, time, undulate\n"
            "m = undulate.Model.preset('serpenoid-granular')\n"
            "print('ready', flush=True)\n"
            "t = time.time()\n"
            "try:\n    m.field(401)\nexcept KeyboardInterrupt:\n"
            "    print('interrupted after %.1f s' % (time.time() - t), flush=True)\n"
            "    sys.exit(3)\n")
    child = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, text=True)
    assert child.stdout.readline().strip() == "ready"
    import signal
    import time
    time.sleep(1.0)
    child.send_signal(signal.SIGINT)
    out, _ = child.communicate(timeout=60)
    assert child.returncode == 3, out
    assert "interrupted" in out
