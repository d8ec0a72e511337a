# Type hints of the formation package (formation/__init__.py).
import os
from typing import Any, Mapping, Optional, Sequence, Union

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
    ideal: Run
    bullet: Run
    differences: list[str]
    summary: dict[str, Any]
    @property
    def deviation(self) -> pandas.DataFrame: ...

def load_scene(scene: SceneLike, settings: Optional[Mapping[str, Any]] = ...) -> Scene: ...
def run(scene: SceneLike, backend: str = ..., out: Optional[ScenePath] = ..., logs: bool = ...,
        overwrite: bool = ..., threads: int = ...) -> Run: ...
def compare(scene: SceneLike, out: Optional[ScenePath] = ..., logs: bool = ...,
            overwrite: bool = ...) -> Comparison: ...
def sweep(path: ScenePath, out: Optional[ScenePath] = ..., jobs: int = ..., force: bool = ...,
          settings: Optional[Mapping[str, Any]] = ...) -> pandas.DataFrame: ...
