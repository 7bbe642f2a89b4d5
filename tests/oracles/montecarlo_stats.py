"""Oracle for crates/montecarlo/src/stats.rs: Wilson score intervals and Spearman rank
correlations computed with scipy (independent of the Rust code).

Run: python3 tests/oracles/montecarlo_stats.py > tests/oracles/montecarlo_stats.json
(scipy 1.17.1, numpy; the statsmodels-free route: scipy.stats.binomtest(...).proportion_ci
with method="wilson", and scipy.stats.spearmanr).
"""
import json

import numpy as np
import scipy
from scipy import stats

wilson = []
for x, n in [(0, 10), (10, 10), (7, 10), (950, 1000), (1, 3), (499, 1000), (12, 40)]:
    ci = stats.binomtest(x, n).proportion_ci(confidence_level=0.95, method="wilson")
    wilson.append({"successes": x, "n": n, "lo": ci.low, "hi": ci.high})

rng = np.random.default_rng(13)
spearman = []
for size, ties in [(50, False), (200, True), (7, True)]:
    x = rng.normal(size=size)
    y = x**3 + rng.normal(scale=0.5, size=size)
    if ties:
        x = np.round(x, 1)
        y = np.round(y, 0)
    rho = stats.spearmanr(x, y).statistic
    spearman.append({"x": x.tolist(), "y": y.tolist(), "rho": float(rho)})

print(json.dumps({"scipy": scipy.__version__, "wilson": wilson, "spearman": spearman}, indent=1))
