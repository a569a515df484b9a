"""The GLN's samples and measures, for train_gln.py: the frame stacks and crops of a dataset, the
loss and accuracy of a batch, the accuracy per frame with a sampled centre and as the agents run it
(each later centre the previous prediction's source node), and a saved member read back."""
import os

import numpy as np
import torch

import gnbench_nn as G


def find_yaml(folders, area):
    for d in folders:
        p = os.path.join(d, area + ".yaml")
        if os.path.exists(p):
            return p
    raise SystemExit(f"train_gln: no {area}.yaml in any --maps folder ({', '.join(folders)})")


# The behaviour of each edge kind (G.BEHAVIOR_ENUM) in the left-right mirrored area: tl and tr swap,
# cf, fd and s are their own mirror (the camera is symmetric about its axis, as for the behaviours'
# --mirror); the crop's nodes, edges and the true edge stay the same.
MIRROR_OF = {"BEHAVIOR_TL": "BEHAVIOR_TR", "BEHAVIOR_TR": "BEHAVIOR_TL"}
MIRROR_KIND = np.array(
    [G.BEHAVIOR_ENUM.index(MIRROR_OF.get(b, b)) for b in G.BEHAVIOR_ENUM], np.int64
)


class Data:
    def __init__(self, trajs, cfg, topos):
        self.trajs, self.cfg, self.topos = trajs, cfg, topos
        self.x = [
            G.to_input(G.resize_nearest(tr.pop("depth"), cfg["width"], cfg["height"]))
            for tr in trajs
        ]  # raw depth freed
        self.items = [
            (i, int(t)) for i, tr in enumerate(trajs) for t in np.nonzero(tr["edge"] >= 0)[0]
        ]
        self._centres = {}

    def stack(self, i, t):
        c = self.cfg["stack"]
        return self.x[i][np.clip(np.arange(t - c + 1, t + 1), 0, None)]

    def centres(self, area, e):
        """The crop centres near edge e's source whose crop holds e."""
        key = (area, e)
        if key not in self._centres:
            topo = self.topos[area]
            self._centres[key] = [
                c for c in topo.nearby(int(topo.src[e])) if e in set(topo.crop(c)["edges"].tolist())
            ]
        return self._centres[key]

    def batch(self, items, centres, mirrored=None):
        """Concatenated subgraphs of (traj, frame) items cropped at `centres`; the true edge's index
        within each graph. mirrored[g]: item g's stack left-right mirrored and its crop's tl and tr
        edges swapped, a frame of the mirrored area (--mirror)."""
        stacks, kinds, ekinds, snd, rcv, ng, eg, target, sizes = [], [], [], [], [], [], [], [], []
        off = 0
        for g, ((i, t), c) in enumerate(zip(items, centres)):
            tr = self.trajs[i]
            crop = self.topos[tr["area"]].crop(c)
            m = mirrored is not None and mirrored[g]
            stacks.append(self.stack(i, t)[:, :, ::-1] if m else self.stack(i, t))
            kinds.append(crop["node_kind"])
            ekinds.append(MIRROR_KIND[crop["edge_kind"]] if m else crop["edge_kind"])
            snd.append(crop["senders"] + off)
            rcv.append(crop["receivers"] + off)
            ng.append(np.full(len(crop["nodes"]), g))
            eg.append(np.full(len(crop["edges"]), g))
            hit = np.nonzero(crop["edges"] == tr["edge"][t])[0]
            target.append(int(hit[0]) if len(hit) else -1)
            sizes.append(len(crop["edges"]))
            off += len(crop["nodes"])
        cat = lambda a: torch.from_numpy(np.concatenate(a).astype(np.int64))  # noqa: E731
        return (
            torch.from_numpy(np.stack(stacks)),
            cat(kinds),
            cat(ekinds),
            cat(snd),
            cat(rcv),
            cat(ng),
            cat(eg),
            torch.tensor(target),
            sizes,
        )


def per_graph(logits, sizes):
    """[sum(sizes)] -> [B, max(sizes)] padded with -inf."""
    out = torch.full((len(sizes), max(sizes)), float("-inf"))
    k = 0
    for g, n in enumerate(sizes):
        out[g, :n] = logits[k : k + n]
        k += n
    return out


def loss_and_hits(model, data, items, centres, mirrored=None):
    stack, nk, ek, s, r, ng, eg, target, sizes = data.batch(items, centres, mirrored)
    logits = per_graph(model.forward_batch(stack, nk, ek, s, r, ng, eg), sizes)
    loss = torch.nn.functional.cross_entropy(logits, target)
    hits = int((logits.argmax(1) == target).sum())
    return loss, hits


def graph_scores(models, stack, nk, ek, s, r, ng, eg, sizes):
    """[B, max(sizes)] scores per graph (-inf padding): one model's logits, or for an ensemble the
    log of its members' mean softmax (the agents' edge probabilities, server/nn LocalizerEnsemble).
    """
    if len(models) == 1:
        return per_graph(models[0].forward_batch(stack, nk, ek, s, r, ng, eg), sizes)
    lp = torch.stack(
        [
            torch.log_softmax(per_graph(m.forward_batch(stack, nk, ek, s, r, ng, eg), sizes), 1)
            for m in models
        ]
    )
    return torch.logsumexp(lp, 0) - float(np.log(len(models)))


def evaluate(models, data, items, centres, bs=64):
    """Cross-entropy and accuracy of a model (a list of one) or an ensemble on sampled centres."""
    for m in models:
        m.eval()
    total, hits = 0.0, 0
    with torch.no_grad():
        for k in range(0, len(items), bs):
            stack, nk, ek, s, r, ng, eg, target, sizes = data.batch(
                items[k : k + bs], centres[k : k + bs]
            )
            scores = graph_scores(models, stack, nk, ek, s, r, ng, eg, sizes)
            total += float(torch.nn.functional.cross_entropy(scores, target)) * len(
                items[k : k + bs]
            )
            hits += int((scores.argmax(1) == target).sum())
    for m in models:
        m.train()
    return total / max(len(items), 1), hits / max(len(items), 1)


def sequential_accuracy(models, data):
    """The agents' protocol: from the trajectory's first annotated node, the next centre is the
    source node of the previous prediction (an ensemble's: the edge of highest mean softmax).
    Accuracy over frames with an annotated edge."""
    for m in models:
        m.eval()
    hits = frames = 0
    with torch.no_grad():
        for i, tr in enumerate(data.trajs):
            topo = data.topos[tr["area"]]
            known = np.nonzero(tr["node"] >= 0)[0]
            if not len(known):
                continue
            centre = int(tr["node"][known[0]])
            T = len(tr["edge"])
            stacks = [
                torch.from_numpy(np.stack([data.stack(i, t) for t in range(k, min(k + 64, T))]))
                for k in range(0, T, 64)
            ]
            u_all = [torch.cat([m.cnn(x) for x in stacks]) for m in models]
            for t in range(T):
                crop = topo.crop(centre)
                if len(crop["edges"]) == 0:
                    pred = -1
                else:
                    z = np.zeros(len(crop["nodes"]), np.int64)
                    graph = (
                        torch.from_numpy(crop["node_kind"]),
                        torch.from_numpy(crop["edge_kind"]),
                        torch.from_numpy(crop["senders"]),
                        torch.from_numpy(crop["receivers"]),
                        torch.from_numpy(z),
                        torch.zeros(len(crop["edges"]), dtype=torch.long),
                    )
                    if len(models) == 1:
                        scores = models[0].graph_logits(u_all[0][t : t + 1], *graph)
                    else:
                        scores = sum(
                            torch.softmax(m.graph_logits(u[t : t + 1], *graph), 0)
                            for m, u in zip(models, u_all)
                        )
                    pred = int(crop["edges"][int(scores.argmax())])
                    centre = int(topo.src[pred])
                if tr["edge"][t] >= 0:
                    frames += 1
                    hits += int(pred == tr["edge"][t])
    for m in models:
        m.train()
    return {"frames": frames, "correct": hits, "accuracy": hits / max(frames, 1)}


def load_gln(path, profile):
    """A GraphLocalizer of `profile` with the weights of a gln .gnw file."""
    header, tensors = G.read_weights(path)
    if header.get("kind") != "gln" or header.get("profile") != profile:
        raise SystemExit(f"train_gln: {path}: not a {profile} graph localisation network")
    model = G.GraphLocalizer(profile)
    missing, unexpected = model.load_state_dict(
        {k: torch.from_numpy(v.copy()) for k, v in tensors.items()}, strict=False
    )
    if unexpected or any(not k.endswith("num_batches_tracked") for k in missing):
        raise SystemExit(
            f"train_gln: {path}: tensors differ from the {profile} GLN's ({missing + unexpected})"
        )
    model.eval()
    return model
