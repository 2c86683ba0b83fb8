#!/usr/bin/python3
"""The host side of the emulated board (tests/system): runs qemu-system-aarch64, talks to QEMU's
monitor (QMP: screendumps, quit) and to the guest agent (commands run in the guest), and reads the
screendumps. Python's standard library only (Debian's python3).

Used by tests/system/run; by hand:
  board.py boot --kernel K --initrd I --disk D --work W --out O --checks board|appliance [...]
"""

import sys

sys.dont_write_bytecode = True  # no __pycache__ in the source tree

import argparse
import base64
import json
import os
import socket
import subprocess
import time

import picture


class Failure(Exception):
    """A check that did not hold: the message says what was expected and what was seen."""


def log(message):
    print(f"== board: {message}", file=sys.stderr, flush=True)


class JsonChannel:
    """Newline-separated JSON objects over a unix socket (QMP and the guest agent both speak it)."""

    def __init__(self, path, timeout):
        deadline = time.monotonic() + timeout
        while True:
            try:
                self.sock = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
                self.sock.connect(path)
                break
            except OSError:
                self.sock.close()
                if time.monotonic() > deadline:
                    raise Failure(f"{path}: QEMU's socket did not appear within {timeout} s")
                time.sleep(0.2)
        self.buffer = b""

    def send(self, obj, prefix=b""):
        self.sock.sendall(prefix + json.dumps(obj).encode() + b"\n")

    def receive(self, timeout):
        """The next JSON object, or None when none arrives within timeout seconds."""
        deadline = time.monotonic() + timeout
        while True:
            # The agent answers guest-sync-delimited with a 0xFF byte first: a line starts after it.
            self.buffer = self.buffer.lstrip(b"\xff\n\r ")
            newline = self.buffer.find(b"\n")
            if newline >= 0:
                line, self.buffer = self.buffer[:newline], self.buffer[newline + 1:]
                try:
                    return json.loads(line)
                except json.JSONDecodeError:
                    continue  # what a restarting agent left half-written
            left = deadline - time.monotonic()
            if left <= 0:
                return None
            self.sock.settimeout(left)
            try:
                chunk = self.sock.recv(1 << 20)
            except socket.timeout:
                return None
            if not chunk:
                raise Failure("QEMU closed the socket (did the machine stop?)")
            self.buffer += chunk

    def close(self):
        self.sock.close()


class Qmp:
    """QEMU's machine protocol: https://www.qemu.org/docs/master/interop/qmp-spec.html"""

    def __init__(self, path):
        self.channel = JsonChannel(path, 30)
        greeting = self.channel.receive(30)
        if not greeting or "QMP" not in greeting:
            raise Failure(f"{path}: no QMP greeting (got {greeting!r})")
        self.execute("qmp_capabilities")

    def execute(self, command, timeout=60, **arguments):
        self.channel.send({"execute": command, "arguments": arguments})
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            reply = self.channel.receive(deadline - time.monotonic())
            if reply is None:
                break
            if "return" in reply:
                return reply["return"]
            if "error" in reply:
                raise Failure(f"QMP {command}: {reply['error'].get('desc', reply['error'])}")
            # anything else is an asynchronous event: not an answer
        raise Failure(f"QMP {command}: no answer within {timeout} s")

    def screendump(self, path):
        self.execute("screendump", filename=path)


class Agent:
    """The QEMU guest agent in the guest (Debian's qemu-guest-agent) over its virtio-serial port."""

    def __init__(self, path):
        self.channel = JsonChannel(path, 30)
        self.sync_id = int(time.time()) & 0xFFFFFF

    def wait(self, timeout):
        """Until the agent answers (it starts late in the boot): how long that took, in seconds."""
        start = time.monotonic()
        while time.monotonic() - start < timeout:
            self.sync_id += 1
            # 0xFF first: resets the agent's parser whatever a previous attempt left in it.
            self.channel.send({"execute": "guest-sync-delimited",
                               "arguments": {"id": self.sync_id}}, prefix=b"\xff")
            deadline = time.monotonic() + 5
            while time.monotonic() < deadline:
                reply = self.channel.receive(deadline - time.monotonic())
                if reply is None:
                    break
                if reply.get("return") == self.sync_id:
                    return time.monotonic() - start
        raise Failure(f"the guest agent did not answer within {timeout} s (see serial.log)")

    def call(self, command, timeout=30, **arguments):
        self.channel.send({"execute": command, "arguments": arguments})
        reply = self.channel.receive(timeout)
        if reply is None:
            raise Failure(f"guest agent {command}: no answer within {timeout} s")
        if "error" in reply:
            raise Failure(f"guest agent {command}: {reply['error'].get('desc', reply['error'])}")
        return reply.get("return")

    def run(self, command, timeout=60, check=True):
        """Runs a shell command in the guest; (exit status, stdout, stderr)."""
        pid = self.call("guest-exec", path="/bin/sh", arg=["-c", command],
                        **{"capture-output": True})["pid"]
        deadline = time.monotonic() + timeout
        while True:
            status = self.call("guest-exec-status", pid=pid)
            if status.get("exited"):
                break
            if time.monotonic() > deadline:
                raise Failure(f"guest: '{command}' still running after {timeout} s")
            time.sleep(0.25)
        out = base64.b64decode(status.get("out-data", "")).decode(errors="replace")
        err = base64.b64decode(status.get("err-data", "")).decode(errors="replace")
        code = status.get("exitcode", -status.get("signal", 1))
        if check and code != 0:
            raise Failure(f"guest: '{command}' exited with {code}: {err.strip() or out.strip()}")
        return code, out, err


class Machine:
    """qemu-system-aarch64 as the board: virt, cortex-a72, virtio disk and GPU, TCG (no KVM here)."""

    def __init__(self, args):
        self.args = args
        os.makedirs(args.work, exist_ok=True)
        os.makedirs(args.out, exist_ok=True)
        self.qmp_path = os.path.join(args.work, "qmp.sock")
        self.agent_path = os.path.join(args.work, "agent.sock")
        for path in (self.qmp_path, self.agent_path):
            if os.path.exists(path):
                os.unlink(path)
        self.serial_log = os.path.join(args.out, "serial.log")
        command = [
            "nice", "-n", "10", "qemu-system-aarch64",
            "-M", "virt", "-cpu", "cortex-a72", "-smp", str(args.cpus), "-m", str(args.memory),
            "-nodefaults", "-no-user-config", "-display", "none",
            "-kernel", args.kernel, "-initrd", args.initrd,
            "-append", "root=/dev/vda rw console=ttyAMA0 systemd.show_status=1",
            "-drive", f"file={args.disk},if=virtio,format=raw",
            "-device", f"virtio-gpu-pci,xres={args.width},yres={args.height}",
            "-chardev", f"file,id=serial0,path={self.serial_log}",
            "-serial", "chardev:serial0",
            "-qmp", f"unix:{self.qmp_path},server=on,wait=off",
            "-chardev", f"socket,id=agent0,path={self.agent_path},server=on,wait=off",
            "-device", "virtio-serial-pci",
            "-device", "virtserialport,chardev=agent0,name=org.qemu.guest_agent.0",
        ]
        log("starting " + " ".join(command[3:]))
        self.started = time.monotonic()
        self.process = subprocess.Popen(command, stdin=subprocess.DEVNULL)
        self.qmp = Qmp(self.qmp_path)
        self.agent = Agent(self.agent_path)

    def screendump(self, name):
        """A screendump as out/NAME.png; the picture (picture.Image)."""
        ppm = os.path.join(self.args.work, name + ".ppm")
        self.qmp.screendump(ppm)
        image = picture.read_ppm(ppm)
        picture.write_png(os.path.join(self.args.out, name + ".png"), image)
        os.unlink(ppm)
        return image

    def stop(self):
        """Ends QEMU at once: the disk is made anew for every run, nothing in it is kept."""
        if self.process.poll() is None:
            try:
                self.qmp.execute("quit", timeout=10)
            except Failure:
                pass
            try:
                self.process.wait(20)
            except subprocess.TimeoutExpired:
                self.process.kill()
                self.process.wait()


class Checks:
    """Records each check's outcome; a failed check does not hide the ones after it."""

    def __init__(self):
        self.passed = 0
        self.failed = []

    def check(self, name, function, *args):
        start = time.monotonic()
        try:
            detail = function(*args)
        except Failure as error:
            self.failed.append(name)
            log(f"FAIL {name}: {error}")
            return False
        self.passed += 1
        log(f"ok   {name} ({time.monotonic() - start:.1f} s){': ' + detail if detail else ''}")
        return True


def wait_for(what, probe, timeout, interval=1.0):
    """Calls probe() until it returns a true value; that value, or a Failure after timeout s."""
    deadline = time.monotonic() + timeout
    last = None
    while time.monotonic() < deadline:
        last = probe()
        if last:
            return last
        time.sleep(interval)
    raise Failure(f"{what}: not within {timeout} s")


def unit_properties(agent, unit, *names):
    _, out, _ = agent.run(f"systemctl show {unit} -p {','.join(names)}")
    props = {}
    for line in out.splitlines():
        key, _, value = line.partition("=")
        props[key] = value
    return props


# ---- the board's own checks (they need no mimic package) ----------------------------------

def check_systemd(m):
    code, out, _ = m.agent.run("systemctl is-system-running --wait", timeout=300, check=False)
    state = out.strip()
    if state != "running":
        _, failed, _ = m.agent.run("systemctl --failed --no-legend --plain", check=False)
        raise Failure(f"systemd says '{state}', expected 'running'; failed units: {failed.strip()}")
    _, version, _ = m.agent.run("uname -r; systemctl --version | head -n 1")
    _, took, _ = m.agent.run("systemd-analyze time | head -n 1", check=False)
    return " / ".join(version.split("\n")[:2]) + "; " + took.strip()


def check_drm(m):
    _, out, _ = m.agent.run(
        "test -c /dev/dri/card0 && basename $(readlink -f /sys/class/drm/card0/device/driver) && "
        "cat /sys/class/drm/card0-*/status /sys/class/drm/card0-*/modes | head -n 3", check=False)
    lines = out.split()
    if not lines or lines[0] != "virtio-pci":
        raise Failure(f"/dev/dri/card0 from virtio-gpu expected; driver and modes: {out.strip()!r}")
    _, module, _ = m.agent.run("test -d /sys/module/virtio_gpu && echo virtio_gpu")
    return f"/dev/dri/card0 ({module.strip()}, connector {' '.join(lines[1:])})"


def check_gpio_sim(m, label, line):
    _, out, _ = m.agent.run("systemctl is-active mimic-gpio-sim.service; gpiodetect")
    if label not in out:
        raise Failure(f"no gpio chip labelled {label} in gpiodetect: {out.strip()!r}")
    chip = next(word for l in out.splitlines() if label in l for word in l.split()[:1])

    def value():
        return m.agent.run(f"gpioget {chip} {line}")[1].strip()

    pull = (f"/sys/devices/platform/$(cat /sys/kernel/config/gpio-sim/mimic/dev_name)/"
            f"{chip}/sim_gpio{line}/pull")
    seen = [value()]
    m.agent.run(f"echo pull-down > {pull}")
    seen.append(value())
    m.agent.run(f"echo pull-up > {pull}")
    seen.append(value())
    if seen != ["1", "0", "1"]:
        raise Failure(f"{chip} line {line}: values {seen} for pull-up, pull-down, pull-up; "
                      "expected 1, 0, 1")
    # The edges a daemon waits for: gpiomon sees the press's falling and rising edge.
    _, events, _ = m.agent.run(
        f"gpiomon --num-events=2 {chip} {line} & sleep 1; mimic-press {line} 300 >/dev/null; wait",
        timeout=30)
    kinds = [e.split()[1] for e in events.splitlines() if e.startswith("event:")]
    if kinds != ["FALLING", "RISING"]:
        raise Failure(f"gpiomon on {chip} {line} during a press: {events.strip()!r}; "
                      "expected a FALLING then a RISING edge")
    return f"{chip} ({label}) line {line}: pull sets 1, 0, 1; a press gives FALLING, RISING"


def check_fakenect_tools(m):
    # Debian's own tools: fakenect (its replay library put first on the library path) running
    # freenect-tiltdemo, which prints the accelerometer the recording's a-*.dump files replay.
    # (Debian's depth tools ask for millimetre or registered depth, which fakenect refuses.)
    code, out, err = m.agent.run(
        "timeout 20 fakenect /usr/local/share/mimic-system-test/recording "
        "stdbuf -oL freenect-tiltdemo", timeout=40, check=False)
    gravity = []
    for line in out.splitlines():
        if "accel[" in line:
            values = line.split("accel[", 1)[1].split("]", 1)[0].split(",")
            gravity.append(sum(float(v) ** 2 for v in values) ** 0.5)
    replayed = [g for g in gravity if 9.5 < g < 10.1]
    if not replayed:
        raise Failure(f"freenect-tiltdemo under fakenect printed no gravity of about 9.81 m/s^2 "
                      f"(exit {code}): {out.strip()[-300:]!r} {err.strip()[-300:]!r}")
    return (f"freenect-tiltdemo under fakenect: {len(replayed)} of {len(gravity)} readings show the "
            f"recording's gravity ({replayed[0]:.2f} m/s^2)")


def check_console_on_screen(m):
    image = m.screendump("console")
    ink = picture.ink_fraction(image)
    if ink < 0.0005:
        raise Failure(f"the virtio-gpu screen is blank ({image.width}x{image.height}, "
                      f"{ink:.4%} lit): expected the kernel's console text")
    return f"{image.width}x{image.height}, {ink:.2%} of the pixels lit (console.png)"


def collect_journal(m):
    _, out, _ = m.agent.run("journalctl -b --no-pager -o short-monotonic", timeout=120)
    with open(os.path.join(m.args.out, "journal.txt"), "w") as f:
        f.write(out)
    return f"{len(out.splitlines())} lines in journal.txt"


def collect_threads(m):
    """mimicd's threads (state, kernel wait channel, CPU time) as out/mimicd-threads.txt: which
    one a stall or a slow frame is in (llvmpipe's workers, the render or the frame thread)."""
    # Per thread from /proc: its name (llvmpipe's workers name themselves), state, wait channel
    # and user + system CPU in clock ticks (ps's TIME column rounds to seconds).
    script = ('p=$(pidof mimicd) || exit 0; echo "tid comm state wchan utime stime"; '
              'for t in /proc/$p/task/*; do '
              'echo "${t##*/} $(cat $t/comm) $(cut -d" " -f3 $t/stat) $(cat $t/wchan) '
              '$(cut -d" " -f14,15 $t/stat)"; done')
    _, out, _ = m.agent.run(script, timeout=60, check=False)
    with open(os.path.join(m.args.out, "mimicd-threads.txt"), "w") as f:
        f.write(out)
    return f"{max(len(out.splitlines()) - 1, 0)} threads in mimicd-threads.txt"


def board_checks(m, checks, args):
    checks.check("the kernel boots to systemd", check_systemd, m)
    checks.check("virtio-gpu gives /dev/dri/card0", check_drm, m)
    checks.check("gpio-sim chip: a line follows its pull", check_gpio_sim, m, args.gpio_label,
                 args.gpio_line)
    checks.check("fakenect replays in the guest", check_fakenect_tools, m)
    # With the package installed mimicd owns the screen from boot on: no console to see there
    # (the appliance's checks look at what it draws instead).
    if args.checks == "board":
        checks.check("the screen shows the console", check_console_on_screen, m)


def pace(source, dest, factor):
    """Copies a fakenect dump with its wall-clock times (the first number in each file name, which
    fakenect sleeps by) stretched by factor: the emulated board runs several times slower than the
    real one, and the replay should last through the screendumps. The timestamps the callbacks
    receive (the second number) and the files' contents are unchanged."""
    with open(os.path.join(source, "INDEX.txt")) as f:
        names = [line.strip() for line in f if line.strip()]
    if not names:
        raise Failure(f"{source}/INDEX.txt lists no file")
    def parts(name):
        try:
            kind, wall, rest = name.split("-", 2)
            return kind, float(wall), rest
        except ValueError:
            raise Failure(f"{source}/INDEX.txt: '{name}' is not TYPE-WALLCLOCK-TIMESTAMP.ext")
    start = parts(names[0])[1]
    os.makedirs(dest)
    renamed = []
    for name in names:
        kind, wall, rest = parts(name)
        new = f"{kind}-{start + (wall - start) * factor:.6f}-{rest}"
        os.link(os.path.join(source, name), os.path.join(dest, new))
        renamed.append(new)
    with open(os.path.join(dest, "INDEX.txt"), "w") as f:
        f.write("\n".join(renamed) + "\n")
    return sum(1 for n in names if n.startswith("d-"))


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = parser.add_subparsers(dest="command", required=True)
    boot = sub.add_parser("boot", help="boot the disk and run the checks")
    boot.add_argument("--kernel", required=True)
    boot.add_argument("--initrd", required=True)
    boot.add_argument("--disk", required=True)
    boot.add_argument("--work", required=True, help="sockets and scratch files")
    boot.add_argument("--out", required=True, help="screendumps, journal, serial log")
    boot.add_argument("--checks", choices=["board", "appliance"], default="board")
    boot.add_argument("--cpus", type=int, default=2)
    boot.add_argument("--memory", type=int, default=2048)
    boot.add_argument("--width", type=int, default=1280)
    boot.add_argument("--height", type=int, default=720)
    boot.add_argument("--gpio-label", default="mimic-buttons")
    boot.add_argument("--gpio-line", type=int, default=17)
    boot.add_argument("--frames", type=int, default=0, help="depth frames in the recording")
    boot.add_argument("--boot-timeout", type=int, default=600)
    boot.add_argument("--config", help="the appliance config the guest runs (appliance checks)")
    boot.add_argument("--references", help="folder of the host's rest renders, NAME.png")
    boot.add_argument("--start-timeout", type=int, default=300,
                      help="seconds for mimicd to send READY")
    boot.add_argument("--replay-seconds", type=float, default=60,
                      help="how long the paced recording plays")
    paced = sub.add_parser("pace", help="copy a fakenect dump with its playback slowed down")
    paced.add_argument("source")
    paced.add_argument("dest")
    paced.add_argument("factor", type=float)
    args = parser.parse_args()
    if args.command == "pace":
        try:
            print(pace(args.source, args.dest, args.factor))
        except Failure as error:
            print(f"board.py pace: {error}", file=sys.stderr)
            return 1
        return 0

    checks = Checks()
    machine = None
    try:
        machine = Machine(args)
        took = machine.agent.wait(args.boot_timeout)
        log(f"the guest agent answers {took:.0f} s after QEMU started")
        board_checks(machine, checks, args)
        if args.checks == "appliance":
            import appliance
            appliance.checks(machine, checks, args)
    except Failure as error:
        checks.failed.append("the machine")
        log(f"FAIL: {error}")
    finally:
        if machine is not None:
            try:
                checks.check("the guest journal collected", collect_journal, machine)
            except Exception as error:  # the machine may be gone: say so, keep the verdict
                log(f"journal not collected: {error}")
            machine.stop()
    print(f"system: {checks.passed} passed, {len(checks.failed)} failed")
    return 1 if checks.failed else 0


if __name__ == "__main__":
    # appliance.py imports this file as `board`: without this, that import would load it a second
    # time, its Failure would be another class, and Checks.check (here, __main__) would let every
    # appliance failure through as a traceback that ends the run before the later checks.
    sys.modules.setdefault("board", sys.modules[__name__])
    sys.exit(main())
