# Type hints of the formation package (formation/__init__.py).
import os
from typing import Any, Mapping, Optional, Protocol, Sequence, Union

import numpy
import pandas

ScenePath = Union[str, "os.PathLike[str]"]
SceneLike = Union["Scene", ScenePath, Mapping[str, Any]]

class InputError(ValueError): ...

class Scene:
    @property
    def name(self) -> str: ...
    @property
    def robots(self) -> list[str]: ...
    @property
    def warnings(self) -> list[str]: ...
    @property
    def settings(self) -> list[str]: ...
    def with_set(self, changes: Mapping[str, Any]) -> "Scene": ...
    def to_yaml(self) -> str: ...

class Run:
    scene: Scene
    backend: str
    out: Optional[str]
    status: str
    message: str
    summary: dict[str, Any]
    timing: dict[str, Any]
    @property
    def trajectory(self) -> pandas.DataFrame: ...
    @property
    def tracker(self) -> pandas.DataFrame: ...
    def frames(self, camera: str = ..., size: tuple[int, int] = ...,
               times: Optional[Sequence[float]] = ..., gl: str = ...) -> list["numpy.ndarray"]: ...

class Comparison:
    scene: Scene
    out: Optional[str]
    status: str
    message: str
    backends: list[str]
    runs: dict[str, Run]
    ideal: Run
    bullet: Run
    differences: list[str]
    summary: dict[str, Any]
    engines: Optional[dict[str, Any]]
    def __getattr__(self, backend: str) -> Run: ...
    def against(self, backend: str) -> tuple[list[str], dict[str, Any], pandas.DataFrame]: ...
    @property
    def deviation(self) -> pandas.DataFrame: ...

class Law(Protocol):
    """A formation law: compute(t, level) -> (v_cmd, theta_cmd) for the level's robots; an
    optional reset(robots) and a `keys` dict (docs/laws.md)."""
    def compute(self, t: float, level: Any) -> tuple[Any, Any]: ...

Laws = Optional[Mapping[str, Law]]
Plugins = Optional[Union[ScenePath, Sequence[ScenePath]]]

class Simulation:
    scene: Scene
    backend: str
    out: Optional[str]
    def __init__(self, scene: SceneLike, backend: str = ..., out: Optional[ScenePath] = ...,
                 logs: bool = ..., overwrite: bool = ..., threads: int = ..., laws: Laws = ...,
                 plugins: Plugins = ...) -> None: ...
    @property
    def t(self) -> float: ...
    @property
    def done(self) -> bool: ...
    @property
    def state(self) -> pandas.DataFrame: ...
    def step(self, n: int = ...,
             commands: Optional[Mapping[str, tuple[float, float]]] = ...) -> "Simulation": ...
    def close(self) -> Run: ...
    def run_to_end(self) -> Run: ...
    def __enter__(self) -> "Simulation": ...
    def __exit__(self, *exc: Any) -> None: ...

def load_scene(scene: SceneLike, settings: Optional[Mapping[str, Any]] = ..., laws: Laws = ...,
               plugins: Plugins = ...) -> Scene: ...
def run(scene: SceneLike, backend: str = ..., out: Optional[ScenePath] = ..., logs: bool = ...,
        overwrite: bool = ..., threads: int = ..., laws: Laws = ...,
        plugins: Plugins = ...) -> Run: ...
def compare(scene: SceneLike, out: Optional[ScenePath] = ..., logs: bool = ...,
            overwrite: bool = ..., laws: Laws = ..., plugins: Plugins = ...,
            backends: Sequence[str] = ...) -> Comparison: ...
def sweep(path: ScenePath, out: Optional[ScenePath] = ..., jobs: int = ..., force: bool = ...,
          settings: Optional[Mapping[str, Any]] = ..., laws: Laws = ...,
          plugins: Plugins = ...) -> pandas.DataFrame: ...
def load_plugin(path: ScenePath) -> str: ...
def law_names() -> list[str]: ...
