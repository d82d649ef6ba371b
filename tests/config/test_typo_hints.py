"""A typo in a group name gets "did you mean" as a key's does, and a list key given one value is told its list form."""

from __future__ import annotations

import pytest

from wavelander.config import compose
from wavelander.errors import ConfigError


def test_a_misspelt_group_suggests_the_group() -> None:
    with pytest.raises(ConfigError) as error:
        compose(["vehicel=x2"])
    assert error.value.one_line() == "'vehicel' is not a config option; fix: did you mean vehicle?"


def test_a_list_key_given_one_value_is_told_the_list_form() -> None:
    with pytest.raises(ConfigError) as error:
        compose(["eval.vehicles=cf2"])
    assert error.value.one_line() == "eval.vehicles takes a list, not one value; fix: write eval.vehicles=[cf2]"
