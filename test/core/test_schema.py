"""The parameter error every check raises (core.schema): it names the field and says why."""

import pytest

from hydraulic_loading.core.schema import ParameterError


def test_parameter_error_names_the_field_and_the_reason():
    err = ParameterError("inner.k_1", "is outside [1.0, 100000.0] 1/s")
    assert err.name == "inner.k_1" and err.reason.startswith("is outside")
    assert str(err) == "inner.k_1: is outside [1.0, 100000.0] 1/s"
    with pytest.raises(ValueError):
        raise err
