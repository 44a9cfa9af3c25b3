"""The tuned polarity head (scorer-v5): its numpy forward pass against the encoder itself,
the low-rank merge against explicitly patched weights, persistence, bad files, and that the
shipped head was trained on the corpus in this repository."""

from __future__ import annotations

import hashlib
import json
from pathlib import Path

import numpy as np
import pytest

from bimnav import LanguageError
from bimnav.language.encoder import Encoder
from bimnav.language.head import CLASSES
from bimnav.language.head import Member as HeadMember
from bimnav.language.tuned import (FULL_TARGETS, LAYOUT, LORA_TARGETS, N_LAYERS, Member,
                                   TunedHead, pooled)

ROOT = Path(__file__).resolve().parent.parent
SENTENCES = ["Nobody has fenced off the lift shaft.", "The saw is off and unplugged.",
             "Go to room B", "watch the grinders in the kitchen, they are running all day"]


@pytest.fixture(scope="module")
def encoder() -> Encoder:
    return Encoder.load()


def make_head(encoder: Encoder, first: int = 4, rank: int = 3, seed: int = 0,
              zero: bool = False) -> TunedHead:
    rng = np.random.default_rng(seed)
    lora, full = {}, {}
    for i in range(first, N_LAYERS):
        for t in LORA_TARGETS:
            out_dim, in_dim = encoder.w[f"encoder.layer.{i}.{t}.weight"].shape
            a = rng.normal(0, 0.05, (rank, in_dim)).astype(np.float32)
            b = (np.zeros((out_dim, rank)) if zero else rng.normal(0, 0.05, (out_dim, rank))
                 ).astype(np.float32)
            lora[f"{i}.{t}"] = (a, b)
        for name in FULL_TARGETS:
            v = np.asarray(encoder.w[f"encoder.layer.{i}.{name}"], np.float32)
            full[f"{i}.{name}"] = v if zero else v + rng.normal(0, 0.01, v.shape).astype(np.float32)
    k = 2 * 384 + 6
    member = Member(lora, full, HeadMember(np.zeros(k), np.ones(k), rng.normal(0, 0.05, (k, 8)),
                                           np.zeros(8), rng.normal(0, 0.5, (8, 3)), np.zeros(3)))
    return TunedHead(first, [member], {"note": "t"})


def last_states(enc: Encoder, sentences: list[str]) -> tuple[np.ndarray, np.ndarray]:
    ids, mask = enc.tokenize(sentences)
    return enc._forward(ids, mask), mask


def test_zero_update_reproduces_the_encoder(encoder):
    """With no low-rank update and the original vectors, the tuned layers are the encoder's
    own: pooled states equal those of the full forward pass, and the masked mean, L2
    normalised, is the sentence embedding."""
    head = make_head(encoder, zero=True)
    got = head.features(encoder, SENTENCES)
    x, mask = last_states(encoder, SENTENCES)
    want = pooled(x, mask)
    assert np.abs(got - want).max() < 1e-5
    mean = got[:, :384] / np.linalg.norm(got[:, :384], axis=1, keepdims=True)
    assert np.abs(mean - encoder.encode(SENTENCES)).max() < 1e-5


@pytest.mark.parametrize("first", [3, 5])
def test_low_rank_merge_equals_patched_weights(encoder, first):
    """Oracle: an encoder whose weights were patched by hand, W + B·A and the new vectors."""
    head = make_head(encoder, first=first, seed=first)
    patched = dict(encoder.w)
    for i in range(first, N_LAYERS):
        p = f"encoder.layer.{i}."
        for t in LORA_TARGETS:
            a, b = head.members[0].lora[f"{i}.{t}"]
            patched[p + t + ".weight"] = np.asarray(encoder.w[p + t + ".weight"]) + b @ a
        for name in FULL_TARGETS:
            patched[p + name] = head.members[0].full[f"{i}.{name}"]
    oracle = Encoder(patched, encoder.tokenizer, "patched")
    x, mask = last_states(oracle, SENTENCES)
    assert np.abs(head.features(encoder, SENTENCES) - pooled(x, mask)).max() < 1e-4


def test_padding_does_not_change_a_sentence(encoder):
    head = make_head(encoder)
    sc = np.zeros((1, 6))
    alone = head.proba(encoder, SENTENCES[:1], sc)
    batch = head.proba(encoder, SENTENCES, np.zeros((len(SENTENCES), 6)))
    assert np.abs(alone[0] - batch[0]).max() < 1e-6
    assert np.allclose(batch.sum(1), 1.0) and head.proba(encoder, [], sc[:0]).shape == (0, 3)


def test_pooled_is_masked():
    x = np.arange(2 * 3 * 2, dtype=float).reshape(2, 3, 2)
    mask = np.array([[1, 1, 0], [1, 0, 0]])
    out = pooled(x, mask)
    assert out.tolist() == [[1.0, 2.0, 2.0, 3.0], [6.0, 7.0, 6.0, 7.0]]


def test_save_load_round_trip(encoder, tmp_path):
    head = make_head(encoder)
    path = tmp_path / "t.npz"
    head.save(path)
    back = TunedHead.load(path)
    assert back.meta["note"] == "t" and back.meta["layout"] == LAYOUT and back.first == 4
    sc = np.random.default_rng(1).normal(size=(len(SENTENCES), 6))
    assert np.abs(back.proba(encoder, SENTENCES, sc) - head.proba(encoder, SENTENCES, sc)
                  ).max() < 1e-5
    assert back.sha256 == hashlib.sha256(path.read_bytes()).hexdigest()


def test_bad_tuned_files_name_the_file(encoder, tmp_path):
    junk = tmp_path / "junk.npz"
    junk.write_bytes(b"not a zip")
    with pytest.raises(LanguageError, match="junk.npz"):
        TunedHead.load(junk)
    with pytest.raises(LanguageError, match="nothere.npz"):
        TunedHead.load(tmp_path / "nothere.npz")
    other = tmp_path / "other.npz"
    np.savez(other, meta=np.frombuffer(json.dumps({"layout": "x"}).encode(), dtype=np.uint8))
    with pytest.raises(LanguageError, match="layout"):
        TunedHead.load(other)
    head = make_head(encoder)
    del head.members[0].lora["5.output.dense"]
    cut = tmp_path / "cut.npz"
    head.save(cut)
    with pytest.raises(LanguageError, match="cut.npz.*5.output.dense"):
        TunedHead.load(cut)


def test_an_ensemble_averages_its_members(encoder, tmp_path):
    """Oracle: the mean of the members' own probabilities, each member alone in a head."""
    a, b = make_head(encoder, seed=1), make_head(encoder, seed=2)
    both = TunedHead(4, a.members + b.members)
    sc = np.random.default_rng(3).normal(size=(len(SENTENCES), 6))
    want = (a.proba(encoder, SENTENCES, sc) + b.proba(encoder, SENTENCES, sc)) / 2
    assert np.abs(both.proba(encoder, SENTENCES, sc) - want).max() < 1e-9
    path = tmp_path / "two.npz"
    both.save(path)
    back = TunedHead.load(path)
    assert len(back.members) == 2 and back.meta["members"] == 2
    assert np.abs(back.proba(encoder, SENTENCES, sc) - want).max() < 1e-5


def test_shipped_head_was_trained_on_this_corpus():
    """Retrain with scripts/train_polarity_tuned.py after changing the corpus or the
    scorer's rules: the shipped file records the sha256 of every file it was trained on, and
    that its numpy forward pass matched the JAX model it was trained as."""
    head = TunedHead.load()
    files = head.meta["files"]
    corpus = sorted((ROOT / "training" / "polarity").glob("train_*.jsonl"))
    assert corpus and {p.name for p in corpus} <= set(files)
    for p in corpus:
        assert files[p.name] == hashlib.sha256(p.read_bytes()).hexdigest(), p.name
    evaluation = ["prompts_dev.jsonl", "prompts_heldout.jsonl"] + [
        p.name for p in (ROOT / "tests" / "data").glob("prompts_blind[3-9].jsonl")]
    assert len(evaluation) >= 5
    for name in evaluation:
        assert name not in files  # never trained on
    assert head.meta["numpy_vs_jax_max_abs_diff"] < 1e-3
    assert set(CLASSES) == set(next(iter(head.meta["rows"].values())))


def test_kept_lower_states_equal_recomputed_ones(encoder):
    """The scorer hands the head the frozen layers' output kept from the prompt's own
    forward pass (``Encoder.keep_layer``); it must equal running those layers again."""
    head = make_head(encoder)
    old = encoder.keep_layer
    try:
        encoder.keep_layer = head.first
        _, words = encoder.encode_words(SENTENCES)
    finally:
        encoder.keep_layer = old
    kept = [w.lower for w in words]
    assert all(k is not None and k.shape[1] == 384 for k in kept)
    assert np.abs(head.features(encoder, SENTENCES, kept)
                  - head.features(encoder, SENTENCES)).max() < 1e-5
    # one missing entry: everything is recomputed, same answer
    assert np.abs(head.features(encoder, SENTENCES, kept[:-1] + [None])
                  - head.features(encoder, SENTENCES)).max() < 1e-5
