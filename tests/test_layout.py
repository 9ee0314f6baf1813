"""The tests mirror the package: every module ``rpr3alg/WING/NAME.py`` has its test file
``tests/WING/test_NAME.py``, or says here in one line why not."""
from .helpers import ROOT

#: modules without a test file of their own, and why
WITHOUT_TEST_FILE = {
    "__main__.py": "the command line's entry point, run by tests/workflow/test_cli.py",
    "core/errors.py": "the exception classes; their messages are checked where each is raised",
}


def _modules():
    package = ROOT / "rpr3alg"
    return sorted(str(p.relative_to(package)) for p in package.rglob("*.py")
                  if p.name != "__init__.py" and "__pycache__" not in p.parts)


def test_every_module_has_its_test_file_or_says_why_not():
    missing = []
    for module in _modules():
        wing, _, name = module.rpartition("/")
        test = ROOT / "tests" / wing / f"test_{name}"
        if not test.exists() and module not in WITHOUT_TEST_FILE:
            missing.append(f"{module}: no {test.relative_to(ROOT)}")
    assert not missing, "\n".join(missing)


def test_the_exemptions_are_modules_without_a_test_file():
    # an exemption outlives neither its module nor the absence of its test file
    modules = set(_modules())
    for module in WITHOUT_TEST_FILE:
        wing, _, name = module.rpartition("/")
        assert module in modules, module
        assert not (ROOT / "tests" / wing / f"test_{name}").exists(), module
