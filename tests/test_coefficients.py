import math

import pytest

import coefficients
from coefficients import CoefficientError

HONG_TABLE9 = {
    "X_u": -20.40, "Y_v": -13.51, "Z_w": -42.88, "N_r": -1.55,
    "X_udot": -6.48, "Y_vdot": -19.27, "Z_wdot": -26.39, "N_rdot": -0.48,
    "X_uu": -18.20, "Y_vv": -34.25, "Z_ww": -87.33, "N_rr": -8.24,
}


def test_shipped_sets():
    assert {"hong2022", "bluerov2_heavy"} <= set(coefficients.available())
    for name in coefficients.available():
        c = coefficients.load(name)
        assert c.name == name and c.source


def test_hong2022_is_table9_and_table1():
    c = coefficients.load("hong2022")
    for k, v in HONG_TABLE9.items():
        assert getattr(c, k) == v, k
    assert (c.mass, c.weight, c.buoyancy, c.length, c.width, c.height) == (16.5, 162.0, 165.0, 0.7615, 0.435, 0.22)
    assert "estimated" in c.notes["I_z"].lower()
    assert c.m11 == pytest.approx(22.98) and c.m22 == pytest.approx(35.77)
    assert c.m33 == pytest.approx(42.89) and c.m44 == pytest.approx(1.08)
    assert c.net_buoyancy == pytest.approx(3.0)


def test_round_trip_is_exact(tmp_path):
    for name in coefficients.available():
        c = coefficients.load(name)
        path = tmp_path / f"{name}.toml"
        c.to_toml(path)
        again = coefficients.load(path)
        assert again == c
        again.to_toml(tmp_path / "again.toml")
        assert (tmp_path / "again.toml").read_text() == path.read_text()


def test_round_trip_with_uncertainty_and_odd_floats(tmp_path):
    c = coefficients.load("hong2022").with_values(X_u=-20.400000000000002, N_r=-1.0 / 3.0)
    unc = coefficients.Uncertainty(("X_u", "X_uu"), ((0.25, 0.01), (0.01, 0.09)))
    c = coefficients.CoefficientSet(**{**c.values(), "name": c.name, "source": 'quote " and \\ slash',
                                       "notes": dict(c.notes), "uncertainty": unc})
    c.to_toml(tmp_path / "u.toml")
    again = coefficients.load(tmp_path / "u.toml")
    assert again == c
    assert again.std_errors == pytest.approx({"X_u": 0.5, "X_uu": 0.3})


def _write(tmp_path, text):
    path = tmp_path / "bad.toml"
    path.write_text(text)
    return path


def _hong_text():
    return coefficients.to_toml_text(coefficients.load("hong2022"))


def test_malformed_toml_names_file(tmp_path):
    path = _write(tmp_path, "name = \n[vehicle")
    with pytest.raises(CoefficientError, match=r"bad\.toml.*malformed TOML"):
        coefficients.load(path)


def test_unknown_key_named(tmp_path):
    path = _write(tmp_path, _hong_text().replace("[linear_damping]", "[linear_damping]\nX_v = -1.0"))
    with pytest.raises(CoefficientError, match=r"bad\.toml.*linear_damping.*unknown key.*X_v"):
        coefficients.load(path)


def test_unknown_section_named(tmp_path):
    path = _write(tmp_path, _hong_text() + "\n[extras]\nfoo = 1\n")
    with pytest.raises(CoefficientError, match="extras"):
        coefficients.load(path)


def test_missing_key_named(tmp_path):
    lines = [ln for ln in _hong_text().splitlines() if not ln.startswith("Z_ww")]
    path = _write(tmp_path, "\n".join(lines))
    with pytest.raises(CoefficientError, match=r"quadratic_damping.*missing.*Z_ww"):
        coefficients.load(path)


def test_positive_damping_named(tmp_path):
    path = _write(tmp_path, _hong_text().replace("N_rr = -8.24", "N_rr = 8.24"))
    with pytest.raises(CoefficientError, match=r"bad\.toml.*N_rr.*<= 0.*8\.24"):
        coefficients.load(path)


def test_non_number_named(tmp_path):
    path = _write(tmp_path, _hong_text().replace("X_u = -20.4", 'X_u = "fast"'))
    with pytest.raises(CoefficientError, match=r"X_u.*number"):
        coefficients.load(path)


@pytest.mark.parametrize(
    ("field", "value", "pattern"),
    [
        ("mass", 0.0, "mass.*> 0"),
        ("I_z", -1.0, "I_z.*> 0"),
        ("length", math.nan, "length.*finite"),
        ("X_u", math.inf, "X_u.*finite"),
        ("X_uu", 1.0, "X_uu.*<= 0"),
        ("Y_vdot", 100.0, "Y_vdot.*m22"),
        ("N_rdot", 5.0, "N_rdot.*m44"),
    ],
)
def test_validation_names_field_and_value(field, value, pattern):
    with pytest.raises(CoefficientError, match=pattern):
        coefficients.load("hong2022").with_values(**{field: value})


def test_unknown_set_lists_available():
    with pytest.raises(CoefficientError, match="hong2022"):
        coefficients.load("nonexistent_set")
    with pytest.raises(CoefficientError, match="no such file"):
        coefficients.load("missing/dir/file.toml")


def test_sets_are_frozen():
    c = coefficients.load("hong2022")
    with pytest.raises(AttributeError):
        c.X_u = 1.0  # type: ignore[misc]
    with pytest.raises(TypeError):
        c.notes["X_u"] = "x"  # type: ignore[index]


def test_bad_uncertainty_rejected():
    with pytest.raises(CoefficientError, match="positive semi-definite"):
        coefficients.Uncertainty(("X_u", "X_uu"), ((1.0, 2.0), (2.0, 1.0)))
    with pytest.raises(CoefficientError, match="unknown"):
        coefficients.Uncertainty(("X_q",), ((1.0,),))


def test_no_import_cycles_and_no_auv_env_in_the_library():
    # coefficients <- auv_env <- agents; inside coefficients the module graph is acyclic (function-local imports
    # count too: they only hide a cycle). __main__ is an application entry point and may use auv_env.
    import ast
    import graphlib
    from pathlib import Path

    root = Path(coefficients.__file__).parent
    graph = {}
    for path in root.glob("*.py"):
        name = "coefficients" if path.stem == "__init__" else f"coefficients.{path.stem}"
        deps = set()
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.ImportFrom) and node.module:
                deps.add(node.module)
                deps.update(f"{node.module}.{a.name}" for a in node.names)
            elif isinstance(node, ast.Import):
                deps.update(a.name for a in node.names)
        if path.stem != "__main__":
            assert not {d for d in deps if d.split(".")[0] in ("auv_env", "agents")}, (name, deps)
        graph[name] = {d for d in deps if d.startswith("coefficients")} - {name}
    graph = {k: {d for d in v if d in graph} for k, v in graph.items()}

    graphlib.TopologicalSorter(graph).static_order()  # raises CycleError on a cycle
