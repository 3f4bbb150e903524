"""The campaign folder's guard (no runs): a folder of another campaign, of other code, of this campaign
without --resume, or a non-empty non-campaign folder is refused."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from sil.campaign import MANIFEST, CampaignError, campaign_sha256, check_folder, code_sha256


def test_the_folder_guard(tmp_path: Path) -> None:
    code = code_sha256()
    sha = campaign_sha256("scenario", code)
    check_folder(tmp_path / "new", sha, resume=False)  # absent: fine
    out = tmp_path / "c"
    out.mkdir()
    (out / MANIFEST).write_text(json.dumps({"campaign_sha256": sha, "code_sha256": code, "scenario": "s"}))
    check_folder(out, sha, resume=True)
    with pytest.raises(CampaignError, match="--resume"):
        check_folder(out, sha, resume=False)
    with pytest.raises(CampaignError, match="another campaign"):
        check_folder(out, campaign_sha256("other scenario", code), resume=True)
    (out / MANIFEST).write_text(json.dumps({"campaign_sha256": "0" * 64, "code_sha256": "1" * 64}))
    with pytest.raises(CampaignError, match="runs of other code"):
        check_folder(out, sha, resume=True)
    assert campaign_sha256("scenario", "1" * 64) != sha
    (out / MANIFEST).unlink()
    (out / "notes.txt").write_text("mine")
    with pytest.raises(CampaignError, match="holds no campaign"):
        check_folder(out, sha, resume=True)
