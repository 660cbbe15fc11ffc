"""numpy dtypes, shapes and NaN; errors as Python exceptions with the CLI's messages."""
import os
import subprocess

import numpy as np
import pytest

import repmon


def test_other_dtypes_and_strided_arrays_are_converted():
    x = np.random.default_rng(3).normal(size=2000)
    reference = repmon.density(x, grid_size=128).density
    np.testing.assert_array_equal(repmon.density(x.astype(np.float32).astype(np.float64), grid_size=128).density,
                                  repmon.density(x.astype(np.float32), grid_size=128).density)
    doubled = np.repeat(x, 2)[::2]  # a strided view
    np.testing.assert_array_equal(repmon.density(doubled, grid_size=128).density, reference)
    ints = np.arange(100)
    assert repmon.density(ints).sample_count == 100
    assert repmon.density(list(x[:50])).sample_count == 50


def test_two_dimensional_input_is_refused():
    with pytest.raises(TypeError):
        repmon.density(np.ones((10, 3)))


def test_nan_and_bad_options_raise_value_error():
    with pytest.raises(ValueError, match="finite"):
        repmon.density(np.array([1.0, np.nan, 2.0, 3.0]))
    with pytest.raises(ValueError, match="foo"):
        repmon.density(np.arange(10.0), bandwidth="foo")
    with pytest.raises(ValueError, match="metric"):
        repmon.distance(np.arange(10.0), np.arange(10.0) + 1, "euclid")
    with pytest.raises(ValueError, match="one of drift, nominal"):
        repmon.cusum(np.ones(5))
    with pytest.raises(ValueError, match="contiguous"):
        repmon.monitor(np.arange(12.0), ["a"] * 4 + ["b"] * 4 + ["a"] * 4, nominal=3)


def test_a_label_that_comes_back_is_named_by_its_index_in_the_call():
    # Entries 8 and 9 are NaN and skipped; the label that comes back is entry 10, not kept entry 8.
    values = np.arange(14.0)
    values[[8, 9]] = np.nan
    groups = np.array([0] * 4 + [1] * 4 + [2] * 2 + [0] * 4)
    with pytest.raises(ValueError, match=r"groups\[10\]: execution '0' appears again"):
        repmon.monitor(values, groups, nominal=3, missing="skip")


def test_the_messages_are_the_clis(tmp_path, cli):
    (tmp_path / "a.csv").write_text("x\n1\n2\n3\n4\n")
    r = subprocess.run([os.environ["REPMON_EXE"], "density", "--input", str(tmp_path / "a.csv"),
                        "--bandwidth", "wide"], capture_output=True, text=True)
    with pytest.raises(ValueError) as python_error:
        repmon.density(np.arange(4.0), bandwidth="wide")
    assert str(python_error.value) in r.stderr


def test_a_config_error_names_the_key(source_dir):
    with pytest.raises(ValueError, match="<config>: /tasks: expected a non-empty array"):
        repmon.simulate({"tasks": [], "executions": -1})
    with pytest.raises(ValueError, match="unknown key"):
        repmon.run({"study": "wear-test", "colour": 1}, base_dir=source_dir + "/configs")


def test_fit_sech_tanh_recovers_noiseless_parameters():
    v = np.linspace(-300, 300, 241)
    w = repmon.sech_tanh_weights(v, 0.02, 0.05, 1.5)
    np.testing.assert_allclose(w, 1.5 * np.tanh(0.02 * v) / np.cosh(0.05 * v), rtol=1e-12)
    fit = repmon.fit_sech_tanh(v, w)
    assert fit["converged"]
    assert abs(fit["alpha"] - 0.02) < 1e-6 and abs(fit["beta"] - 0.05) < 1e-6
