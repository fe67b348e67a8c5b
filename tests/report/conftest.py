"""One quick report build shared by the report tests."""

from __future__ import annotations

import pytest

from swarmstab.report import build as report_build


@pytest.fixture(scope="session")
def built(tmp_path_factory):
    out = tmp_path_factory.mktemp("report")
    return out, report_build.build(out, quick=True)
