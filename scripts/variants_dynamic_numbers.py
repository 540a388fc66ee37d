"""Print the least stable σ and f of two-roller with each dynamic variant at Table 1 (docs/variants-dynamic.md)."""

import numpy as np

from calstudy.numerics.variant_linear import variant_eigenanalysis
from calstudy.physics.variants import variant_model

for names in (["free-spin"], ["transit-lag"]):
    model = variant_model("two-roller", names)
    eig = variant_eigenanalysis(model, model.parameters())
    i = int(np.argmax(eig.growth_rate))
    print(f"{'+'.join(names)}: least stable sigma {eig.growth_rate[i]:+.6g} 1/s at f {abs(eig.frequency_hz[i]):.4f} Hz")
    print(eig.table())
