"""Reading and writing the project's files safely (no ROS, no neural networks).

`yamlfile` parses YAML with `yaml.safe_load` and remembers the line of every field,
`fields` reads typed values from it, `errors.InputError` is the one bad-input error (one
line naming the file, the field and the line), and `atomic` writes outputs so that no
half-written file is ever left behind.  Both `ann_core` and the simulator build on it.
"""
from safeio.errors import InputError

__all__ = ["InputError"]
