#!/usr/bin/env python3
"""What each pair of participants exchanged in a loopback capture of a secure run (issue 21,
item 2: which step of the secure start-up a stalled pair did not finish).

Reads a capture of bench/secure_start.sh --capture with tshark and prints, for every ordered pair
of participants whose names match --names (default: the services and the expert), the
authentication handshake messages one sent the other (DDS:Auth:PKI-DH Req / Reply / Final, in
clear under DDS Security) and the protected RTPS messages (SRTPS, everything after the
handshake: the crypto tokens, the secure discovery of endpoints, heartbeats, data) sent to the
other's unicast ports, with the times of the first and the last.

Usage: bench/rtps_pairs.py CAPTURE.pcap [--names REGEX]
"""
import argparse
import collections
import re
import shutil
import subprocess
import sys

FIELDS = [
    "frame.time_relative", "rtps.guidPrefix.src", "udp.dstport", "rtps.sm.id",
    "rtps.param.entityName", "rtps.locator.port", "rtps.pgm.dst_participant_guid",
    "rtps.pgm.data_holder.class_id",
]


def frames(pcap):
    if shutil.which("tshark") is None:
        sys.exit("rtps_pairs.py needs tshark (Wireshark's RTPS dissector): apt-get install tshark")
    cmd = ["tshark", "-r", pcap, "-Y", "rtps", "-T", "fields", "-E", "separator=\t",
           "-E", "occurrence=a", "-E", "aggregator=,"]
    for f in FIELDS:
        cmd += ["-e", f]
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    for line in out.splitlines():
        cols = (line.split("\t") + [""] * len(FIELDS))[: len(FIELDS)]
        yield dict(zip(FIELDS, cols))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("pcap")
    ap.add_argument("--names", default=r"^arl-(policy|reward|sim-worker|expert)")
    args = ap.parse_args()
    name_of = {}
    claims = collections.defaultdict(list)  # port -> [(first announced, prefix)]
    rows = list(frames(args.pcap))
    for r in rows:  # the participants' announcements: names and unicast ports
        src, t = r["rtps.guidPrefix.src"], float(r["frame.time_relative"] or 0)
        if not r["rtps.param.entityName"]:
            continue
        if src not in name_of:
            # The first name of a DATA(p) is the participant's.
            name_of[src] = r["rtps.param.entityName"].split(",")[0]
        for p in {int(p) for p in r["rtps.locator.port"].split(",") if p}:
            if all(prefix != src for _, prefix in claims[p]):
                claims[p].append((t, src))

    def owner(port, t):
        # A replaced participant's ports go to the next one: the latest to announce them by t.
        held = [prefix for since, prefix in claims.get(port, []) if since <= t]
        return held[-1] if held else None
    chosen = {p for p, n in name_of.items() if re.search(args.names, n)}
    label = {p: f"{name_of[p]}#{p[-6:]}" for p in name_of}
    Cell = lambda: {"Req": 0, "Reply": 0, "Final": 0, "srtps": 0, "first": None, "last": None}
    pairs = collections.defaultdict(Cell)
    for r in rows:
        src, t = r["rtps.guidPrefix.src"], float(r["frame.time_relative"] or 0)
        if src not in chosen:
            continue
        dsts = [g[:24] for g in r["rtps.pgm.dst_participant_guid"].split(",") if g]
        for dst, cls in zip(dsts, r["rtps.pgm.data_holder.class_id"].split(",")):
            if dst in chosen and "+" in cls:
                pairs[(src, dst)][cls.rsplit("+", 1)[1]] += 1
        if "0x33" in r["rtps.sm.id"].split(","):  # SRTPS_PREFIX: a protected RTPS message
            dst = owner(int(r["udp.dstport"] or 0), t)
            if dst in chosen and dst != src:
                c = pairs[(src, dst)]
                c["srtps"] += 1
                c["first"] = t if c["first"] is None else c["first"]
                c["last"] = t
    print(f"{'from':<34} {'to':<34} {'Req':>4} {'Reply':>5} {'Final':>5} {'SRTPS':>6}  first-last (s)")
    for a in sorted(chosen, key=lambda p: label[p]):
        for b in sorted(chosen, key=lambda p: label[p]):
            if a == b:
                continue
            c = pairs.get((a, b), Cell())
            span = "-" if c["first"] is None else f"{c['first']:.2f}-{c['last']:.2f}"
            print(f"{label[a]:<34} {label[b]:<34} {c['Req']:>4} {c['Reply']:>5} {c['Final']:>5} "
                  f"{c['srtps']:>6}  {span}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
