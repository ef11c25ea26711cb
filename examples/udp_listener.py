#!/usr/bin/env python3
"""Prints the tracks percept master streams over UDP (percept master --udp 127.0.0.1:21234)."""
import json, socket, sys

port = int(sys.argv[1]) if len(sys.argv) > 1 else 21234
count = int(sys.argv[2]) if len(sys.argv) > 2 else 0  # stop after this many packets (0: never)
sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
sock.bind(("127.0.0.1", port))
seen = 0
while count == 0 or seen < count:
    packet = json.loads(sock.recv(65536))
    stamp = packet["header"]["stamp"]["sec"] + packet["header"]["stamp"]["nsec"] * 1e-9
    for t in packet.get("people_tracks", []):
        print(f"{stamp:.3f} person {t['id']} at ({t['x']:.2f}, {t['y']:.2f}) height {t['height']:.2f}")
    for t in packet.get("pose_tracks", []):
        head = t["joints"].get("HEAD")
        where = f"head ({head['x']:.2f}, {head['y']:.2f}, {head['z']:.2f})" if head else "no head"
        print(f"{stamp:.3f} skeleton {t['id']} {t.get('face_name', '')} {where}, {len(t['joints'])} joints")
    seen += 1
    sys.stdout.flush()
