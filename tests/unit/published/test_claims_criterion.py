"""A reduction claim is judged two-sided: within 20 points of the published reduction."""

from __future__ import annotations

import pytest

from npmdm_cli.published.claims import TOLERANCE_POINTS, within_points


@pytest.mark.parametrize(
    ("simulated", "published", "holds"),
    [
        (97.6, 70.4, False),  # Table 18 under the machine model: far better than published
        (90.4, 70.4, True),  # the upper edge
        (50.4, 70.4, True),  # the lower edge
        (50.3, 70.4, False),
        (-19.6, 74.8, False),  # Table 4 under the nominal simulation
        (66.2, 22.3, False),  # DFMRAC vs new MRAC, Table 8, nominal: held one-sided
    ],
)
def test_within_points_is_two_sided(simulated, published, holds):
    assert TOLERANCE_POINTS == 20.0
    assert within_points(simulated, published) is holds
