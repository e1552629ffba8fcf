"""The Rust extension (PyO3). Inputs: a file path or JSON text (with `base` for relative paths);
outputs: JSON text in the files' schemas. Use the typed API in `graspless` instead."""

from os import PathLike
from typing import Optional, Union

_Path = Union[str, PathLike[str]]

class GrasplessError(ValueError):
    """Bad input or an error, with the command line's one-line message."""

def modes(path: Optional[_Path] = None, json: Optional[str] = None, all: bool = False) -> str: ...
def run(path: Optional[_Path] = None, json: Optional[str] = None, base: Optional[_Path] = None) -> str: ...
def plan(path: Optional[_Path] = None, json: Optional[str] = None, base: Optional[_Path] = None) -> str: ...
def verify(
    path: Optional[_Path] = None,
    json: Optional[str] = None,
    task_path: Optional[_Path] = None,
    task_json: Optional[str] = None,
    base: Optional[_Path] = None,
) -> str: ...
def show(output: _Path, path: Optional[_Path] = None, json: Optional[str] = None) -> None: ...
