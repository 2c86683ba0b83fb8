"""The appliance's checks on the emulated board (tests/system/board.py --checks appliance): mimicd
as the mimic package installs it, started by systemd at boot, replaying the simulated visitor
through fakenect and drawing through GBM/KMS on virtio-gpu; the buttons on the gpio-sim chip.

What is checked is what issue 12 and systemd/system/mimicd.service promise: READY (the unit is
active only after it), a STATUS line naming the character, WATCHDOG pings while frames flow, a
button press switching the character, attract mode when the recording ends (a lost device), a
SIGKILL restarted by systemd, and a bad configuration's exit status (78) ending the restarts.
Pictures are compared with the host's own renders of the characters' rest poses (picture.py).
"""

import os
import re
import time

import picture
from board import Failure, collect_threads, log, unit_properties, wait_for

UNIT = "mimicd.service"
BAD_CONFIG_EXIT = 78  # EX_CONFIG, the unit's RestartPreventExitStatus


def parse_usec(text):
    """Seconds from systemctl show's time span ("1min", "10s", "500ms", "1min 30s", "0")."""
    units = {"us": 1e-6, "ms": 1e-3, "s": 1.0, "min": 60.0, "h": 3600.0}
    total = 0.0
    for number, unit in re.findall(r"([0-9.]+)\s*(us|ms|min|s|h)?", text):
        total += float(number) * units[unit or "us"]
    return total


def characters(config_path):
    """The characters in button order, as the appliance config lists them (their file stems)."""
    with open(config_path) as f:
        names = re.findall(r'^file\s*=\s*"characters/([^"/]+)\.toml"', f.read(), re.M)
    if len(names) < 2:
        raise Failure(f"{config_path}: expected at least two [[character]] files, found {names}")
    return names


def next_character_line(config_path):
    """The button line whose short press is next_character."""
    with open(config_path) as f:
        text = f.read()
    for block in text.split("[[buttons.button]]")[1:]:
        line = re.search(r"^line\s*=\s*(\d+)", block, re.M)
        action = re.search(r'^action\s*=\s*"([a-z_]+)"', block, re.M)
        if line and action and action.group(1) == "next_character":
            return int(line.group(1))
    raise Failure(f"{config_path}: no button with action = \"next_character\"")


class Appliance:
    def __init__(self, machine, args):
        self.m = machine
        self.args = args
        self.names = characters(args.config)
        self.button = next_character_line(args.config)
        self.references = {}
        for name in self.names[:2]:
            path = os.path.join(args.references, f"{name}.png")
            self.references[name] = picture.Mask(picture.read_png(path))
        self.shots = {}

    def props(self, *names):
        return unit_properties(self.m.agent, UNIT, *names)

    def journal(self, since="", priority=""):
        flags = f"-u {UNIT} -b --no-pager -o short-monotonic"
        if since:
            flags += f" --since=@{since}"
        if priority:
            flags += f" -p {priority}"
        return self.m.agent.run(f"journalctl {flags}", timeout=60)[1]

    def guest_time(self):
        return self.m.agent.run("date +%s.%N")[1].strip()

    def shot(self, name):
        image = self.m.screendump(name)
        mask = picture.Mask(image)
        self.shots[name] = mask
        return mask

    def closest(self, mask):
        """(the reference character the mask looks most like, its similarity, all similarities)."""
        scores = {n: 1.0 - picture.difference(mask, ref) for n, ref in self.references.items()}
        best = max(scores, key=scores.get)
        return best, scores[best], scores

    # ---- the checks, in the order they run ----

    def started(self):
        def active():
            p = self.props("ActiveState", "SubState", "Result")
            if p["ActiveState"] == "failed":
                raise Failure(f"{UNIT} failed at start (Result={p['Result']}); journal:\n"
                              + self.journal()[-1500:])
            return p["ActiveState"] == "active" and p
        wait_for(f"{UNIT} active (READY)", active, self.args.start_timeout, 2)
        p = self.props("MainPID", "StatusText", "NRestarts", "ExecMainStartTimestampMonotonic",
                       "ActiveEnterTimestampMonotonic")
        self.first_pid = p["MainPID"]
        took = (int(p["ActiveEnterTimestampMonotonic"]) -
                int(p["ExecMainStartTimestampMonotonic"])) / 1e6
        if "Started " not in self.journal():
            raise Failure("systemd logged no 'Started' for the unit (READY) in the journal")
        if not p["StatusText"]:
            raise Failure("READY arrived without a STATUS line")
        return f"READY {took:.1f} s after exec (pid {self.first_pid}); STATUS: {p['StatusText']}"

    def character_on_screen(self):
        mask = self.shot("start")
        share, box = mask.fraction(), mask.box()
        if not 0.005 < share < 0.6:
            raise Failure(f"start.png: {share:.2%} of the screen unlike its backdrop; a character "
                          "fills between 0.5 % and 60 %")
        best, score, scores = self.closest(mask)
        if best != self.names[0]:
            raise Failure(f"start.png looks most like {best} ({scores}), expected the first "
                          f"character {self.names[0]}")
        return (f"{share:.1%} of the screen, box {tuple(round(b, 2) for b in box)}, most like "
                f"{best}'s rest render ({score:.2f}; {scores})")

    def follows_visitor(self):
        status = self.props("StatusText")["StatusText"]
        masks = []
        # Shots further apart than a frame takes under TCG (about 10 s at 640x480).
        for i in range(1, 4):
            time.sleep(12)
            masks.append(self.shot(f"tracking-{i}"))
        changes = [picture.difference(a, b) for a, b in zip(masks, masks[1:])]
        self.tracking_change = max(changes)
        if self.tracking_change < 0.08:
            raise Failure(f"tracking-1..3.png barely change ({changes}): the character does not "
                          f"move with the visitor (STATUS: {status})")
        return f"shape changes {['%.2f' % c for c in changes]} between shots; STATUS: {status}"

    def button_switches(self):
        before = self.props("StatusText")["StatusText"]
        since = self.guest_time()
        _, out, _ = self.m.agent.run(f"mimic-press {self.button} 150")
        want = self.names[1]

        def switched():
            status = self.props("StatusText")["StatusText"]
            return want in status and status
        status = wait_for(f"STATUS naming {want} after the press", switched, 30, 1)
        # STATUS changes when the frame thread switches; under TCG (0.1 fps at 640x480) the
        # screen shows the new character one or two frames later: look again for a minute.
        def on_screen():
            best, score, scores = self.closest(self.shot("switched"))
            return best == want and (best, score, scores)
        try:
            best, score, scores = wait_for(f"{want} on screen after the press", on_screen, 60, 5)
        except Failure:
            best, _, scores = self.closest(self.shots["switched"])
            raise Failure(f"switched.png looks most like {best} ({scores}) a minute after STATUS "
                          f"named {want}")
        lines = self.journal(since=since)
        if want not in lines:
            raise Failure(f"the journal since the press does not mention {want}:\n{lines[-800:]}")
        return (f"{out.strip()}: STATUS '{before}' -> '{status}'; switched.png most like {want} "
                f"({score:.2f}; {scores})")

    def attract_when_replay_ends(self):
        # fakenect neither loops nor exits at the end of the dump: the daemon sees a lost device,
        # which its STATUS line names ("no Kinect", app/kiosk.cpp's status_line), in attract mode.
        def lost():
            status = self.props("StatusText")["StatusText"]
            return re.search(r"no Kinect|nobody in front", status) and status
        status = wait_for("STATUS saying attract mode after the recording's end", lost,
                          self.args.replay_seconds + 60, 2)
        # The frame on screen when STATUS changes is still the last tracked one (under TCG a frame
        # takes about 10 s): the idle shots come after a few frames' time, as far apart as the
        # tracking shots.
        time.sleep(30)
        a = self.shot("attract-1")
        time.sleep(12)
        b = self.shot("attract-2")
        idle = picture.difference(a, b)
        if not self.tracking_change > 1.5 * idle:
            raise Failure(f"the idle character changes as much as the tracked one ({idle:.2f} vs "
                          f"{self.tracking_change:.2f}): the motion did not come from the visitor")
        if self.props("ActiveState")["ActiveState"] != "active":
            raise Failure("mimicd is not running after the recording's end")
        return f"STATUS: {status}; idle change {idle:.2f} vs tracked {self.tracking_change:.2f}"

    def watchdog(self):
        p = self.props("WatchdogUSec", "WatchdogTimestampMonotonic")
        first = int(p["WatchdogTimestampMonotonic"] or 0)
        # mimicd pings at half the period (the test's drop-in sets it for TCG): wait for one ping
        # more, with a margin for the guest agent's own delays.
        period = parse_usec(p["WatchdogUSec"])
        if period <= 0:
            raise Failure(f"the unit has no watchdog (WatchdogUSec={p['WatchdogUSec']})")
        wait = period / 2 + 5
        time.sleep(wait)
        second = int(self.props("WatchdogTimestampMonotonic")["WatchdogTimestampMonotonic"] or 0)
        if not second > first > 0:
            raise Failure(f"no WATCHDOG ping in {wait:.0f} s (last ping at {first} then {second} "
                          f"us, WatchdogUSec={p['WatchdogUSec']})")
        if "watchdog timeout" in self.journal().lower():
            raise Failure("the journal has a watchdog timeout")
        return f"last ping moved {(second - first) / 1e6:.1f} s in {wait:.0f} s (WatchdogUSec={p['WatchdogUSec']})"

    def no_errors(self):
        errors = self.journal(priority="err")
        lines = [l for l in errors.splitlines() if l.strip() and not l.startswith("-- ")]
        if lines:
            raise Failure("errors in mimicd's journal:\n" + "\n".join(lines[:20]))
        return "no line at priority err or above"

    def sigkill_restarts(self):
        p = self.props("MainPID", "NRestarts")
        self.m.agent.run(f"systemctl kill --kill-who=main --signal=SIGKILL {UNIT}")

        def restarted():
            q = self.props("MainPID", "NRestarts", "ActiveState")
            return (q["ActiveState"] == "active" and q["MainPID"] not in ("0", p["MainPID"])
                    and int(q["NRestarts"]) == int(p["NRestarts"]) + 1 and q)
        q = wait_for("mimicd restarted after SIGKILL", restarted, self.args.start_timeout + 10, 2)
        return f"pid {p['MainPID']} killed, pid {q['MainPID']} READY, NRestarts {q['NRestarts']}"

    def bad_config_stops(self):
        # A config that mimic check refuses: an unknown solver. Restart picks it up.
        self.m.agent.run("cp /etc/mimic/mimic.toml /etc/mimic/mimic.toml.good && "
                         "sed -i 's/^solver = .*/solver = \"no-such-solver\"/' /etc/mimic/mimic.toml")
        before = int(self.props("NRestarts")["NRestarts"])
        self.m.agent.run(f"systemctl restart {UNIT}", check=False, timeout=120)

        def failed():
            q = self.props("ActiveState", "Result", "ExecMainStatus", "NRestarts")
            return q["ActiveState"] == "failed" and q
        q = wait_for("mimicd failed on the bad config", failed, 60, 2)
        time.sleep(8)  # four RestartSec=2s: a restart loop would have started again by now
        r = self.props("ActiveState", "NRestarts", "ExecMainStatus")
        if int(q["ExecMainStatus"]) != BAD_CONFIG_EXIT:
            raise Failure(f"mimicd exited with {q['ExecMainStatus']} on a bad config, expected "
                          f"{BAD_CONFIG_EXIT} (RestartPreventExitStatus)")
        # systemctl restart sets NRestarts back to 0: the count to keep is the one at the failure.
        if r["ActiveState"] != "failed" or int(r["NRestarts"]) != int(q["NRestarts"]):
            raise Failure(f"a restart followed the bad config: {r} (NRestarts was "
                          f"{q['NRestarts']} when it failed, {before} before the restart)")
        reason = self.journal(priority="err").strip().splitlines()[-1:]
        self.m.agent.run("mv /etc/mimic/mimic.toml.good /etc/mimic/mimic.toml")
        return f"exit {q['ExecMainStatus']}, unit {r['ActiveState']}, no restart; journal: {reason}"


def checks(machine, record, args):
    app = Appliance(machine, args)
    if not record.check("mimicd READY with a STATUS line", app.started):
        return
    record.check("a character on screen", app.character_on_screen)
    record.check("it moves with the replayed visitor", app.follows_visitor)
    record.check("mimicd's threads collected", collect_threads, machine)
    record.check("a button press switches the character", app.button_switches)
    record.check("attract mode when the recording ends", app.attract_when_replay_ends)
    record.check("WATCHDOG pings while frames flow", app.watchdog)
    record.check("no errors in mimicd's journal", app.no_errors)
    record.check("SIGKILL: systemd restarts mimicd", app.sigkill_restarts)
    record.check("a bad config's exit status stops the restarts", app.bad_config_stops)
    log("appliance checks done")
