"""ann_core: the generic ANN framework of "A Neural Network Controller for Webots".

Networks come from YAML script files, training and testing from YAML case files;
backpropagation, Hebbian and Oja learning; recurrent settling; safe serialization.
No ROS here: the controller nodes build on this package.
"""
from ann_core.case import Case, Task, load_case
from ann_core.network import Ann, generate
from ann_core.script import ScriptSpec, parse_script
from ann_core.serialize import load, save
from ann_core.training import TaskResult, run_case
from safeio.errors import InputError

__all__ = ["Ann", "InputError", "Case", "ScriptSpec", "Task", "TaskResult", "generate",
           "load", "load_case", "parse_script", "run_case", "save"]
