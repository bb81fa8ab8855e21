"""Every public function, class, method and property of spinpaint has a docstring (help(sp.Solver) is useful)."""

import inspect

import spinpaint as sp


def test_every_public_name_has_a_docstring():
    missing = []
    for name in sp.__all__:
        obj = getattr(sp, name)
        if name == "__version__":
            continue
        if not (inspect.getdoc(obj) or "").strip():
            missing.append(name)
        if inspect.isclass(obj):
            for attr, member in vars(obj).items():
                if attr.startswith("_") and attr != "__init__":
                    continue
                if callable(member) or isinstance(member, property):
                    if not (inspect.getdoc(member) or "").strip():
                        missing.append(f"{name}.{attr}")
    assert not missing, missing
    assert (inspect.getdoc(sp) or "").count("\n") > 10


def test_the_extension_s_functions_have_docstrings_too():
    missing = [n for n, f in vars(sp._core).items() if not n.startswith("__") and callable(f) and not f.__doc__]
    assert not missing, missing


def test_solve_s_docstring_lists_every_option():
    doc = inspect.getdoc(sp.Solver.solve)
    for option in ("rho", "variant", "boundary", "boundary_edges", "boundary_tangent", "tolerance", "max_iterations",
                   "place", "warm_start", "KeyboardInterrupt"):
        assert option in doc, option
    assert "Solver.boundary_vertices" in inspect.getdoc(sp.apply)
