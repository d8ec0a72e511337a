"""The command line given ``--python-law NAME=FILE.py:CLASS``: ``formation run``, ``compare``,
``sweep`` (Slurm's tasks included), ``collect`` and ``validate`` start this when the option is
given. It imports each class from its file, makes one object of it (as
``formation.run(scene, laws={NAME: CLASS()})`` is given one), and runs the same command line
with those laws in this process. A sweep's cases each get a ``copy.deepcopy`` of it, as
``formation.sweep(..., laws=...)`` does."""
import importlib.util
import os
import sys

from . import _core, _law_entries


def _fail(message):
    print(f"formation: error: {message}", file=sys.stderr)
    return 1


def _specs(arguments):
    """The values of every --python-law, as given."""
    specs = []
    for i, argument in enumerate(arguments):
        if argument == "--python-law" and i + 1 < len(arguments):
            specs.append(arguments[i + 1])
        elif argument.startswith("--python-law="):
            specs.append(argument[len("--python-law="):])
    return specs


def _load(spec):
    """(name, law object) of NAME=FILE.py:CLASS; raises ValueError saying what is wrong."""
    name, equals, rest = spec.partition("=")
    path, colon, class_name = rest.rpartition(":")
    if not equals or not name or not colon or not path or not class_name:
        raise ValueError(f"--python-law {spec}: expected NAME=FILE.py:CLASS, e.g. "
                         f"my_law=laws/my_law.py:MyLaw")
    if not os.path.isfile(path):
        raise ValueError(f"--python-law {spec}: {path}: no such file")
    module_name = f"formation_python_law_{name}"
    module_spec = importlib.util.spec_from_file_location(module_name, path)
    if module_spec is None:
        raise ValueError(f"--python-law {spec}: {path}: not a Python file")
    module = importlib.util.module_from_spec(module_spec)
    sys.modules[module_name] = module  # so that copy.deepcopy finds its class again
    try:
        module_spec.loader.exec_module(module)
    except Exception as error:  # the user's file: say which and why, without a traceback
        raise ValueError(f"--python-law {spec}: {path} raised on import: "
                         f"{type(error).__name__}: {error}") from None
    law_class = getattr(module, class_name, None)
    if not isinstance(law_class, type):
        raise ValueError(f"--python-law {spec}: {path} has no class {class_name}")
    try:
        return name, law_class()
    except Exception as error:
        raise ValueError(f"--python-law {spec}: {class_name}() raised: "
                         f"{type(error).__name__}: {error}") from None


def main(arguments):
    laws = {}
    try:
        for spec in _specs(arguments):
            name, law = _load(spec)
            if name in laws:
                return _fail(f"--python-law {spec}: law {name!r} is given twice")
            laws[name] = law
        entries = _law_entries(laws)
    except (ValueError, TypeError) as error:
        return _fail(str(error))
    except _core.InputError as error:
        return _fail(str(error))
    return _core.command_line(["formation"] + list(arguments), laws, entries)
