"""Output folders checked before any work: a folder there or to be made whose nearest
existing parent really takes a file; nothing made by the check."""
import pytest

from safeio import atomic
from safeio.errors import InputError


def test_a_folder_to_be_made_under_a_writable_one_is_accepted_and_not_made(tmp_path):
    target = tmp_path / "a" / "b"
    assert atomic.check_folder(target, "--report") == target
    assert not (tmp_path / "a").exists() and list(tmp_path.iterdir()) == []
    assert atomic.check_folder(tmp_path, "--report") == tmp_path                 # there already


@pytest.mark.parametrize("make, words", [
    (lambda tmp: tmp / "file", "is a file"),
    (lambda tmp: tmp / "file" / "sub", "not a folder"),
    (lambda tmp: "/proc/no_such/sub", "cannot write in /proc"),
    (lambda tmp: " ", "empty folder name"),
])
def test_a_folder_that_cannot_be_made_is_one_error_naming_the_option(tmp_path, make, words):
    (tmp_path / "file").write_text("x")
    with pytest.raises(InputError) as err:
        atomic.check_folder(make(tmp_path), "--record")
    assert str(err.value).startswith("--record") and words in str(err.value)
