"""The encoders read together (RowEncoders) against a reading by hand per encoder and per tick."""

from __future__ import annotations

import numpy as np
import pytest

from mrrsim.sim.sensors import NOISE_BLOCK, Encoder, RowEncoders


def test_noise_drawn_in_blocks_is_the_stream_drawn_reading_by_reading():
    """Across block ends, with encoders that count, add noise, both, or neither."""
    kinds = [(4096, 1e-3), (None, 2e-3), (409600, 0.0), (None, 0.0)]
    encoders = RowEncoders([Encoder(c, s, np.random.default_rng(b)) for b, (c, s) in enumerate(kinds)])
    by_hand = [np.random.default_rng(b) for b in range(len(kinds))]
    q = np.random.default_rng(99).uniform(-3, 3, size=(2 * NOISE_BLOCK + 7, len(kinds), 2))
    for reading in q:
        expected = []
        for (counts, std), rng, row in zip(kinds, by_hand, reading):
            value = row if counts is None else (2 * np.pi / counts) * np.round(row / (2 * np.pi / counts))
            expected.append(value + rng.normal(0.0, std, size=2) if std > 0 else value)
        np.testing.assert_array_equal(encoders(reading), np.array(expected))


def test_a_quantised_reading_is_a_whole_number_of_counts_nearest_the_angle():
    res = 2 * np.pi / 4096
    q = np.array([[2.5 * res, 3.5 * res], [-2.5 * res, 0.2 * res]])
    reading = RowEncoders([Encoder(4096, 0.0, np.random.default_rng(0))] * 2)(q)
    np.testing.assert_array_equal(reading / res, [[2.0, 4.0], [-2.0, 0.0]])


def test_a_bad_encoder_is_refused():
    with pytest.raises(ValueError, match="counts per revolution must be > 0"):
        Encoder(0, 0.0, np.random.default_rng(0))
