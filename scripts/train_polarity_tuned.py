"""Train the embedded scorer's tuned polarity head (bimnav/data/polarity_tuned.npz).

    pip install ".[train]"                            # JAX, training only; bimnav runs without it
    python scripts/train_polarity_tuned.py            # train 3 seeds on the corpus, write the head
    python scripts/train_polarity_tuned.py --cv 3 --no-write   # 3-fold by file, figures only

The corpus and its rows are those of scripts/polarity_rows.py: every
``training/polarity/train_*.jsonl`` plus the sets the rules were tuned on before any head
existed. Never trained on: the issue's dev set, ``tests/data/prompts_heldout.jsonl`` and the
blind sets 3 and later (measured after training).

The model (see :mod:`bimnav.language.tuned`): LoRA updates of rank ``--rank`` on MiniLM's
layers ``--first`` .. 5, their biases and LayerNorms, and a tanh classifier over the masked
mean and max of the last states plus the six hand-built signals. Layers below ``--first``
are frozen, so their output is computed once with bimnav's numpy encoder and cached in
build/. Adam with a linear warm-up and decay, class-balanced cross-entropy, decoupled
weight decay; one model per ``--seeds`` entry (default 0 1 2), their probabilities
averaged; deterministic for given seeds on one machine.
"""

from __future__ import annotations

import argparse
import datetime as _dt
import math
import pickle
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from polarity_rows import CORPUS, ROOT, TUNED, corpus_rows, sha256  # noqa: E402

from bimnav.language.embedded import Embedded  # noqa: E402
from bimnav.language.encoder import Encoder  # noqa: E402
from bimnav.language.head import CLASSES  # noqa: E402
from bimnav.language.head import Member as HeadMember  # noqa: E402
from bimnav.language.tuned import (FULL_TARGETS, LORA_TARGETS, N_LAYERS,  # noqa: E402
                                   Member, TunedHead)

OUT = ROOT / "python" / "bimnav" / "data" / "polarity_tuned.npz"


def lower_states(encoder: Encoder, segments: list[str], first: int, cache: Path
                 ) -> dict[str, np.ndarray]:
    """The frozen layers' output for each segment (real tokens only), memoised in ``cache``."""
    memo: dict = pickle.loads(cache.read_bytes()) if cache.exists() else {}
    key = (encoder.name, first)
    store = memo.setdefault(key, {})
    todo = sorted({s for s in segments if s not in store}, key=len)
    t0 = time.perf_counter()
    for k in range(0, len(todo), 32):
        batch = todo[k:k + 32]
        x, mask = encoder.states(batch, upto=first)
        for j, s in enumerate(batch):
            store[s] = x[j, :int(mask[j].sum())].astype(np.float32)
    if todo:
        print(f"  lower states of {len(todo)} segments ({time.perf_counter() - t0:.0f} s)",
              file=sys.stderr)
        cache.parent.mkdir(parents=True, exist_ok=True)
        cache.write_bytes(pickle.dumps(memo))
    return store


def train(states: list[np.ndarray], scalars: np.ndarray, labels: np.ndarray,
          base: dict[str, np.ndarray], first: int, rank: int = 8, hidden: int = 64,
          epochs: int = 8, lr: float = 1e-3, batch: int = 32, decay: float = 1e-2,
          seed: int = 0, log: bool = True) -> TunedHead:
    """Fit a :class:`TunedHead` with JAX (imported here: a training-only dependency)."""
    import jax
    import jax.numpy as jnp

    jax.config.update("jax_enable_x64", False)
    rng = np.random.default_rng(seed)
    d = 384
    alpha = 2.0 * rank
    scale = alpha / rank
    mu, sd = scalars.mean(0), scalars.std(0) + 1e-3
    frozen = {f"{i}.{t}": jnp.asarray(base[f"encoder.layer.{i}.{t}.weight"], jnp.float32)
              for i in range(first, N_LAYERS) for t in LORA_TARGETS}
    params: dict = {"lora": {}, "full": {}}
    for i in range(first, N_LAYERS):
        for t in LORA_TARGETS:
            out_dim, in_dim = frozen[f"{i}.{t}"].shape
            params["lora"][f"{i}.{t}"] = (
                jnp.asarray(rng.normal(0, 1 / math.sqrt(in_dim), (rank, in_dim)), jnp.float32),
                jnp.zeros((out_dim, rank), jnp.float32))
        for name in FULL_TARGETS:
            params["full"][f"{i}.{name}"] = jnp.asarray(base[f"encoder.layer.{i}.{name}"],
                                                        jnp.float32)
    k_in = 2 * d + scalars.shape[1]
    params["w1"] = jnp.asarray(rng.normal(0, 1 / math.sqrt(k_in), (k_in, hidden)), jnp.float32)
    params["b1"] = jnp.zeros(hidden, jnp.float32)
    params["w2"] = jnp.asarray(rng.normal(0, 1 / math.sqrt(hidden), (hidden, 3)), jnp.float32)
    params["b2"] = jnp.zeros(3, jnp.float32)

    counts = np.bincount(labels, minlength=3).astype(np.float64)
    cw = jnp.asarray(counts.sum() / (3 * np.maximum(counts, 1)), jnp.float32)

    def ln(x, w, b):
        m = x.mean(-1, keepdims=True)
        v = ((x - m) ** 2).mean(-1, keepdims=True)
        return (x - m) / jnp.sqrt(v + 1e-12) * w + b

    def forward(p, x, mask, sc):
        n, L, _ = x.shape
        bias = (1.0 - mask[:, None, None, :]) * jnp.finfo(jnp.float32).min
        for i in range(first, N_LAYERS):
            def lin(t, name):
                a, b = p["lora"][f"{i}.{name}"]
                return (t @ frozen[f"{i}.{name}"].T + ((t @ a.T) @ b.T) * scale
                        + p["full"][f"{i}.{name}.bias"])

            def heads(t):
                return t.reshape(n, L, 12, 32).transpose(0, 2, 1, 3)
            q, k, v = (heads(lin(x, f"attention.self.{w}")) for w in ("query", "key", "value"))
            s = jax.nn.softmax(q @ k.transpose(0, 1, 3, 2) / math.sqrt(32) + bias, axis=-1)
            ctx = (s @ v).transpose(0, 2, 1, 3).reshape(n, L, d)
            f = p["full"]
            x = ln(lin(ctx, "attention.output.dense") + x,
                   f[f"{i}.attention.output.LayerNorm.weight"],
                   f[f"{i}.attention.output.LayerNorm.bias"])
            h = jax.nn.gelu(lin(x, "intermediate.dense"), approximate=False)
            x = ln(lin(h, "output.dense") + x, f[f"{i}.output.LayerNorm.weight"],
                   f[f"{i}.output.LayerNorm.bias"])
        m = mask[..., None]
        mean = (x * m).sum(1) / jnp.maximum(m.sum(1), 1.0)
        mx = jnp.where(m > 0, x, -1e30).max(1)
        z = jnp.concatenate([mean, mx, sc], 1)
        return jnp.tanh(z @ p["w1"] + p["b1"]) @ p["w2"] + p["b2"]

    def loss(p, x, mask, sc, y):
        logp = jax.nn.log_softmax(forward(p, x, mask, sc))
        nll = -(cw[y] * jnp.take_along_axis(logp, y[:, None], 1)[:, 0]).sum() / cw[y].sum()
        return nll

    steps_per_epoch = math.ceil(len(labels) / batch)
    total = steps_per_epoch * epochs
    warm = max(1, steps_per_epoch // 2)

    @jax.jit
    def step(p, m, v, t, x, mask, sc, y):
        g = jax.grad(loss)(p, x, mask, sc, y)
        rate = lr * jnp.minimum((t + 1) / warm, jnp.maximum(0.0, (total - t) / (total - warm)))
        b1, b2 = 0.9, 0.999
        m = jax.tree_util.tree_map(lambda a, b: b1 * a + (1 - b1) * b, m, g)
        v = jax.tree_util.tree_map(lambda a, b: b2 * a + (1 - b2) * b * b, v, g)
        c1, c2 = 1 - b1 ** (t + 1), 1 - b2 ** (t + 1)
        p = jax.tree_util.tree_map(
            lambda w, a, b: w - rate * ((a / c1) / (jnp.sqrt(b / c2) + 1e-8) + decay * w
                                        * (w.ndim > 1)), p, m, v)
        return p, m, v

    zeros = jax.tree_util.tree_map(jnp.zeros_like, params)
    m_state, v_state = zeros, jax.tree_util.tree_map(jnp.zeros_like, params)
    scn = ((scalars - mu) / sd).astype(np.float32)
    lengths = np.array([len(s) for s in states])
    t = 0
    t0 = time.perf_counter()
    for ep in range(epochs):
        order = rng.permutation(len(labels))
        chunks = [order[k:k + batch * 16] for k in range(0, len(order), batch * 16)]
        batches = []
        for ch in chunks:
            ch = ch[np.argsort(lengths[ch], kind="stable")]
            batches += [ch[k:k + batch] for k in range(0, len(ch), batch)]
        for bi in rng.permutation(len(batches)):
            idx = batches[bi]
            L = int(math.ceil(lengths[idx].max() / 8) * 8)
            x = np.zeros((len(idx), L, d), np.float32)
            mask = np.zeros((len(idx), L), np.float32)
            for j, r in enumerate(idx):
                x[j, :lengths[r]] = states[r]
                mask[j, :lengths[r]] = 1.0
            params, m_state, v_state = step(params, m_state, v_state, t, x, mask, scn[idx],
                                            labels[idx].astype(np.int32))
            t += 1
        if log:
            print(f"    epoch {ep + 1}/{epochs} ({time.perf_counter() - t0:.0f} s)",
                  file=sys.stderr, flush=True)
    lora = {k: (np.asarray(a), np.asarray(b) * scale) for k, (a, b) in params["lora"].items()}
    full = {k: np.asarray(v) for k, v in params["full"].items()}
    d_pool = 2 * d  # the pooled part of the classifier's input is not standardised
    clf = HeadMember(np.r_[np.zeros(d_pool), mu], np.r_[np.ones(d_pool), sd],
                     *(np.asarray(params[k], np.float64) for k in ("w1", "b1", "w2", "b2")))
    head = TunedHead(first, [Member(lora, full, clf)])

    def jax_proba(st: list[np.ndarray], sc: np.ndarray) -> np.ndarray:
        """The trained model's probabilities through JAX (to check the numpy forward)."""
        L = max(len(a) for a in st)
        x = np.zeros((len(st), L, d), np.float32)
        mask = np.zeros((len(st), L), np.float32)
        for j, a in enumerate(st):
            x[j, :len(a)] = a
            mask[j, :len(a)] = 1.0
        z = forward(params, x, mask, ((sc - mu) / sd).astype(np.float32))
        return np.asarray(jax.nn.softmax(z, axis=-1), np.float64)

    head.meta["_jax_proba"] = jax_proba
    return head


def predict(head: TunedHead, states: list[np.ndarray], scalars: np.ndarray,
            batch: int = 64) -> np.ndarray:
    """Class probabilities with bimnav's numpy forward pass (what the scorer runs)."""
    enc = Encoder.load()
    out = np.zeros((len(states), 3))
    order = np.argsort([len(s) for s in states], kind="stable")
    for k in range(0, len(order), batch):
        idx = order[k:k + batch]
        out[idx] = head.proba(enc, [""] * len(idx), scalars[idx], [states[r] for r in idx])
    return out


def sign_figures(p: np.ndarray, y: np.ndarray) -> tuple[float, int, int]:
    """Sign right on polar rows after the scorer's dead zone, and neutral rows moving a 0.5
    prior by 0.1 or more at full weight."""
    dgr = p[:, 2] - p[:, 0]
    dz = np.sign(dgr) * np.maximum(0.0, np.abs(dgr) - 0.2) / 0.8
    polar = y != 1
    want = np.where(y == 2, 1.0, -1.0)
    acc = float((np.sign(dz[polar]) == want[polar]).mean()) if polar.any() else 1.0
    return acc, int((0.48 * np.abs(dz[~polar]) >= 0.1).sum()), int((~polar).sum())


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--cv", type=int, default=0, help="k-fold by file (0: none)")
    ap.add_argument("--no-write", action="store_true")
    ap.add_argument("--first", type=int, default=4, help="first adapted layer")
    ap.add_argument("--rank", type=int, default=8)
    ap.add_argument("--hidden", type=int, default=64)
    ap.add_argument("--epochs", type=int, default=8)
    ap.add_argument("--lr", type=float, default=1e-3)
    ap.add_argument("--decay", type=float, default=1e-2)
    ap.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2],
                    help="one model per seed, averaged")
    ap.add_argument("--members", type=Path, nargs="+", default=None,
                    help="instead of training, average these single-seed head files "
                         "(written by earlier runs with one seed and --out)")
    ap.add_argument("--out", type=Path, default=OUT)
    ap.add_argument("--extra", type=Path, nargs="*", default=[],
                    help="more labelled files to train on")
    args = ap.parse_args()
    if not CORPUS:
        print("no training/polarity/train_*.jsonl found", file=sys.stderr)
        return 2
    backend = Embedded(head=False)
    files = CORPUS + [p for p in TUNED if p.exists()] + list(args.extra)
    data = corpus_rows(backend, files, ROOT / "build" / "polarity-rows.pkl")
    store = lower_states(backend.encoder, [s for p in files for s in data[p][0]], args.first,
                         ROOT / "build" / f"polarity-states-{args.first}.pkl")
    base = {k: np.asarray(v) for k, v in backend.encoder.w.items() if k.startswith("encoder.")}
    hyper = dict(first=args.first, rank=args.rank, hidden=args.hidden, epochs=args.epochs,
                 lr=args.lr, decay=args.decay)

    def gather(paths: list[Path]):
        st = [store[s] for p in paths for s in data[p][0]]
        return st, np.concatenate([data[p][1] for p in paths]), np.concatenate(
            [data[p][2] for p in paths])

    cv = {}
    if args.cv:
        folds = [files[k::args.cv] for k in range(args.cv)]
        held_out_p, held_out_sc, held_out_y = [], [], []
        for k, held in enumerate(folds):
            rest = [p for p in files if p not in held]
            head = train(*gather(rest), base, **hyper, seed=args.seeds[0])
            head.meta.pop("_jax_proba")
            st, sc, y = gather(held)
            p = predict(head, st, sc)
            held_out_p.append(p)
            held_out_sc.append(sc)
            held_out_y.append(y)
            acc, moved, n0 = sign_figures(p, y)
            names = ",".join(p.stem.replace("prompts_", "") for p in held)
            cv[names] = {"sign_right": round(acc, 4), "neutral_moved": moved, "neutral": n0}
            print(f"  fold {k + 1} ({names}): sign right {acc:6.1%}   neutral moving >= 0.1: "
                  f"{moved}/{n0}", flush=True)
        # every row's held-out probabilities with its signals: to choose the scorer's guards
        # on the corpus, not on an evaluation set
        np.savez(ROOT / "build" / "polarity-cv.npz", proba=np.concatenate(held_out_p),
                 scalars=np.concatenate(held_out_sc), labels=np.concatenate(held_out_y))
    if args.no_write:
        return 0
    st, sc, y = gather(files)
    pick = np.random.default_rng(0).choice(len(y), size=min(200, len(y)), replace=False)
    members, diffs, seeds = [], [], []
    if args.members:  # average single-seed heads trained earlier by this script
        for path in args.members:
            one = TunedHead.load(path)
            if one.meta.get("files") != {p.name: sha256(p) for p in files}:
                print(f"{path}: trained on other files; retrain it", file=sys.stderr)
                return 1
            members += one.members
            diffs.append(one.meta["numpy_vs_jax_max_abs_diff"])
            seeds += one.meta["seeds"]
            cv = cv or one.meta.get("cv_by_file", {})  # the single-model figures of a member
    else:
        for seed in args.seeds:
            one = train(*gather(files), base, **hyper, seed=seed)
            jax_p = one.meta.pop("_jax_proba")([st[i] for i in pick], sc[pick])
            diffs.append(float(np.abs(jax_p - predict(one, [st[i] for i in pick], sc[pick])
                                      ).max()))
            members += one.members
            seeds.append(seed)
    head = TunedHead(args.first, members)
    diff = max(diffs)
    train_acc = sign_figures(predict(head, st, sc), y)
    print(f"  {len(members)} members; numpy vs JAX forward: max |dp| {diff:.2e}; training "
          f"rows sign right {train_acc[0]:.1%}")
    if diff > 1e-3:
        print("numpy forward disagrees with the trained JAX model", file=sys.stderr)
        return 1
    head.meta = {
        "trained": _dt.date.today().isoformat(),
        "files": {p.name: sha256(p) for p in files},
        "rows": {p.name: {c: int((data[p][2] == i).sum()) for i, c in enumerate(CLASSES)}
                 for p in files},
        **hyper, "seeds": seeds, "features_from": backend.fingerprint,
        "cv_by_file": cv, "cv_model": f"one model, seed {seeds[0]}",
        "numpy_vs_jax_max_abs_diff": diff, "train_sign_right": round(train_acc[0], 4),
    }
    args.out.parent.mkdir(parents=True, exist_ok=True)
    head.save(args.out)
    print(f"wrote {args.out} ({args.out.stat().st_size // 1024} KiB)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
