#!/usr/bin/env python3
"""The slow side of tests/load/transport_bench.sh: robots on a bad link, against a server on loopback.

  --trickle N  connections that send a plan request one byte a second (and start again when the server closes
               the connection, so N trickle all the time);
  --idle N     keep-alive connections that send one GET /livez, read the answer and then stay open, idle, as a
               bridge's connection between plans.

Runs for --seconds (or until SIGTERM), then prints one JSON line with what happened (answers by status, connections the server
closed, idle connections that never got their first answer). Prints "ready ..." once every idle connection has
had its first answer or waited --first-answer-timeout for it. Python standard library only (asyncio)."""
import argparse
import asyncio
import json
import signal
import sys
import time

PAYLOAD = (b"POST /v1/plan HTTP/1.1\r\nHost: bench\r\nContent-Type: application/json\r\nContent-Length: 100000\r\n\r\n"
           + b"[" * 100000)


async def status_line(reader, timeout):
    line = await asyncio.wait_for(reader.readline(), timeout)
    parts = line.split()
    return int(parts[1]) if len(parts) >= 2 and parts[0].startswith(b"HTTP/") else None


async def trickler(port, stop, stats):
    while not stop.is_set():
        try:
            reader, writer = await asyncio.open_connection("127.0.0.1", port)
        except OSError:
            stats["trickle_connect_errors"] += 1
            await asyncio.sleep(1)
            continue
        stats["trickle_connections"] += 1
        answer = asyncio.ensure_future(status_line(reader, None))
        try:
            for k in range(len(PAYLOAD)):
                if stop.is_set() or answer.done():
                    break
                writer.write(PAYLOAD[k:k + 1])
                await writer.drain()
                await asyncio.wait([answer], timeout=1.0)
        except (OSError, asyncio.IncompleteReadError):
            pass
        if answer.done() and not answer.cancelled() and answer.exception() is None and answer.result():
            code = str(answer.result())
            stats["trickle_answers"][code] = stats["trickle_answers"].get(code, 0) + 1
        else:
            answer.cancel()
        writer.close()


async def idle(port, stop, stats, first_timeout, ready):
    try:
        reader, writer = await asyncio.open_connection("127.0.0.1", port)
    except OSError:
        stats["idle_connect_errors"] += 1
        ready()
        return
    writer.write(b"GET /livez HTTP/1.1\r\nHost: bench\r\n\r\n")
    try:
        code = await status_line(reader, first_timeout)
        await asyncio.wait_for(reader.readuntil(b'{"status":"alive"}'), first_timeout)
        stats["idle_answered" if code == 200 else "idle_other"] += 1
    except (asyncio.TimeoutError, OSError, asyncio.IncompleteReadError):
        stats["idle_unanswered"] += 1
    ready()
    closed = asyncio.ensure_future(reader.read(1))
    await asyncio.wait([closed, asyncio.ensure_future(stop.wait())], return_when=asyncio.FIRST_COMPLETED)
    if closed.done():
        stats["idle_closed_by_server"] += 1
    else:
        closed.cancel()
    writer.close()


async def main():
    p = argparse.ArgumentParser()
    p.add_argument("--port", type=int, required=True)
    p.add_argument("--trickle", type=int, default=500)
    p.add_argument("--idle", type=int, default=1000)
    p.add_argument("--seconds", type=float, default=30)
    p.add_argument("--first-answer-timeout", type=float, default=5)
    a = p.parse_args()
    stats = {"trickle_connections": 0, "trickle_connect_errors": 0, "trickle_answers": {}, "idle_answered": 0,
             "idle_other": 0, "idle_unanswered": 0, "idle_connect_errors": 0, "idle_closed_by_server": 0}
    stop = asyncio.Event()
    pending = a.idle

    def ready():
        nonlocal pending
        pending -= 1
        if pending == 0:
            print(f"ready: {stats['idle_answered']} of {a.idle} idle connections answered", flush=True)

    t0 = time.time()
    tasks = [asyncio.ensure_future(idle(a.port, stop, stats, a.first_answer_timeout, ready)) for _ in range(a.idle)]
    if a.idle == 0:
        print("ready: no idle connections", flush=True)
    tasks += [asyncio.ensure_future(trickler(a.port, stop, stats)) for _ in range(a.trickle)]
    asyncio.get_running_loop().add_signal_handler(signal.SIGTERM, stop.set)  # stop early, still report
    try:
        await asyncio.wait_for(stop.wait(), max(0.0, a.seconds - (time.time() - t0)))
    except asyncio.TimeoutError:
        pass
    stop.set()
    await asyncio.wait(tasks, timeout=5)
    print(json.dumps(stats), flush=True)


if __name__ == "__main__":
    sys.exit(asyncio.run(main()))
