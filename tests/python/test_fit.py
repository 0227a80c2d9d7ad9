"""Fitting alpha from columns: a population made with a known alpha and k gives them back."""

import numpy as np
import pandas as pd
import pytest

import epobvh


def population(alpha=0.3, k=1.7, n=24, seed=2):
    rng = np.random.default_rng(seed)
    sah = rng.uniform(20, 40, n)
    epo = rng.uniform(1, 10, n)
    return pd.DataFrame({"sah": sah, "epo": epo, "m": k * ((1 - alpha) * sah + alpha * epo)})


def test_known_alpha_recovered_from_a_dataframe():
    df = population()
    f = epobvh.fit(df.sah, df.epo, df.m)
    assert f.rows == len(df)
    assert f.proportional.alpha == pytest.approx(0.3, abs=1e-6)
    assert f.proportional.k == pytest.approx(1.7, rel=1e-6)
    assert f.proportional.r2 == pytest.approx(1.0, abs=1e-9)
    assert f.intercept is not None and f.intercept.c0 == pytest.approx(0.0, abs=1e-4)
    assert "alpha" in str(f)
    assert epobvh.fit(df.sah, df.epo, df.m, intercept=False).intercept is None


def test_bad_populations_raise_value_error():
    df = population(n=2)
    with pytest.raises(ValueError):
        epobvh.fit(df.sah, df.epo, df.m)
    with pytest.raises(ValueError, match="one length"):
        epobvh.fit([1, 2, 3], [1, 2], [1, 2, 3])
    with pytest.raises(ValueError, match="loss tukey: must be none, huber or cauchy"):
        epobvh.fit(*population().values.T, loss="tukey")
