"""Where drake-catch's shipped files are, and the one way to name and load them.

The model files and network weights live in the checkout's top-level `models/`, which
the wheel carries as `drake_catch/models/` (pyproject.toml maps it). Either way the
folder holds a `package.xml`, so Drake's PackageMap names each file
`package://drake_catch_models/<file>`, the field's convention for model assets.
"""

from __future__ import annotations

from pathlib import Path

from pydrake.multibody.parsing import PackageMap, Parser
from pydrake.multibody.plant import MultibodyPlant

PACKAGE_NAME = "drake_catch_models"
URL_PREFIX = f"package://{PACKAGE_NAME}/"


def _find_models_dir() -> Path:
    here = Path(__file__).resolve().parent
    for candidate in (here / "models", here.parent / "models"):  # wheel, then checkout
        if (candidate / "package.xml").is_file():
            return candidate
    raise RuntimeError(f"drake-catch's models folder is missing: looked for package.xml "
                       f"in {here / 'models'} and {here.parent / 'models'}")


MODELS_DIR = _find_models_dir()


def checkout_folder(name: str) -> Path:
    """A top-level folder of the source checkout, such as `examples/results`.

    The model cards and results tools write there; an installed wheel has none.
    """
    folder = MODELS_DIR.parent / name
    if not folder.is_dir():
        raise RuntimeError(f"{folder}: not found; this tool runs in a drake-catch checkout")
    return folder


def package_url(file_name: str) -> str:
    """The package:// URL of a shipped file, e.g. package://drake_catch_models/piglet.sdf."""
    return URL_PREFIX + file_name


def package_map() -> PackageMap:
    """A PackageMap that knows only drake-catch's models package."""
    packages = PackageMap.MakeEmpty()
    packages.AddPackageXml(str(MODELS_DIR / "package.xml"))
    return packages


def make_parser(plant: MultibodyPlant) -> Parser:
    """A Parser for `plant` whose package map resolves drake-catch's package:// URLs."""
    parser = Parser(plant)
    parser.package_map().AddPackageXml(str(MODELS_DIR / "package.xml"))
    return parser


def shipped_file(name: str) -> Path:
    """A file in the shipped models folder, by its name there."""
    return MODELS_DIR / name


def resolve_shipped_path(text: str) -> Path:
    """A scenario's path to a file, so that a scenario runs from any folder.

    A package:// URL, a path that exists from the working directory, or `models/<file>`
    naming a shipped file (in a checkout or an installed wheel); else the path as given.
    """
    if text.startswith("package://"):
        try:
            return Path(package_map().ResolveUrl(text))
        except RuntimeError:  # an unknown package or file: the caller says "no such file"
            return Path(text)
    path = Path(text)
    if path.is_absolute() or path.exists():
        return path
    if path.parts[:1] == ("models",) and len(path.parts) > 1:
        shipped = MODELS_DIR.joinpath(*path.parts[1:])
        if shipped.exists():
            return shipped
    return path
