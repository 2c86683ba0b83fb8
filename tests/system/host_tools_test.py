#!/usr/bin/python3
"""Tests of the emulated board's host-side tools that need no emulator (ctest: system_host_tools):
the picture measures on the renderer's own goldens, PNG and PPM in and out, and the replay pacing.
Usage: host_tools_test.py SOURCE_DIR"""

import sys

sys.dont_write_bytecode = True  # no __pycache__ in the source tree

import os
import tempfile
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import board  # noqa: E402
import picture  # noqa: E402

SOURCE_DIR = sys.argv.pop(1) if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "../..")
GOLDEN = os.path.join(SOURCE_DIR, "tests/render/golden")


def golden(name):
    return picture.read_png(os.path.join(GOLDEN, name + ".png"))


class Pictures(unittest.TestCase):
    def test_png_round_trip_keeps_every_pixel(self):
        image = golden("armadillo_rest")
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "copy.png")
            picture.write_png(path, image)
            again = picture.read_png(path)
        self.assertEqual((again.width, again.height), (image.width, image.height))
        self.assertEqual(again.rgb, image.rgb)

    def test_ppm_as_qemu_writes_it(self):
        image = picture.Image(3, 2, bytes(range(18)))
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "dump.ppm")
            with open(path, "wb") as f:
                f.write(b"P6\n# a comment\n3 2\n255\n" + image.rgb)
            self.assertEqual(picture.read_ppm(path).rgb, image.rgb)
            with open(path, "wb") as f:
                f.write(b"P6\n3 2\n255\n" + image.rgb[:-1])
            with self.assertRaisesRegex(ValueError, "dump.ppm: 3x2 needs 18 bytes"):
                picture.read_ppm(path)

    def test_character_found_on_its_backdrop(self):
        for name in ("armadillo_rest", "man_rest"):
            mask = picture.Mask(golden(name))
            left, top, right, bottom = mask.box()
            self.assertGreater(mask.fraction(), 0.005, name)
            self.assertLess(mask.fraction(), 0.6, name)
            # centred on the screen, as the renderer frames a character
            self.assertLess(abs((left + right) / 2 - 0.5), 0.15, name)

    def test_a_character_is_closer_to_itself_bent_than_to_another(self):
        # what the switch check relies on: a pose changes the mask less than a change of character
        armadillo, man = picture.Mask(golden("armadillo_rest")), picture.Mask(golden("man_rest"))
        armadillo_bent, man_bent = (picture.Mask(golden("armadillo_bent")),
                                    picture.Mask(golden("man_bent")))
        self.assertLess(picture.difference(armadillo, armadillo_bent),
                        picture.difference(armadillo_bent, man))
        self.assertLess(picture.difference(man, man_bent), picture.difference(man_bent, armadillo))
        self.assertEqual(picture.difference(man, man), 0.0)

    def test_a_blank_screen_has_no_ink(self):
        black = picture.Image(64, 32, bytes(3 * 64 * 32))
        self.assertEqual(picture.ink_fraction(black), 0.0)
        self.assertEqual(picture.Mask(black).box(), None)


class Pacing(unittest.TestCase):
    def make_dump(self, tmp, names):
        source = os.path.join(tmp, "dump")
        os.makedirs(source)
        for i, name in enumerate(names):
            with open(os.path.join(source, name), "wb") as f:
                f.write(bytes([i]))
        with open(os.path.join(source, "INDEX.txt"), "w") as f:
            f.write("\n".join(names) + "\n")
        return source

    def test_wall_clock_stretched_timestamps_kept(self):
        names = ["a-100.000000-1000.dump", "d-100.000000-1000.pgm", "d-100.033333-3000.pgm"]
        with tempfile.TemporaryDirectory() as tmp:
            dest = os.path.join(tmp, "paced")
            self.assertEqual(board.pace(self.make_dump(tmp, names), dest, 6), 2)
            with open(os.path.join(dest, "INDEX.txt")) as f:
                paced = f.read().split()
            self.assertEqual(paced, ["a-100.000000-1000.dump", "d-100.000000-1000.pgm",
                                     "d-100.199998-3000.pgm"])
            with open(os.path.join(dest, paced[2]), "rb") as f:
                self.assertEqual(f.read(), bytes([2]))

    def test_a_name_fakenect_would_not_read_is_refused(self):
        with tempfile.TemporaryDirectory() as tmp:
            source = self.make_dump(tmp, ["d-100.0-1000.pgm", "depth.pgm"])
            with self.assertRaisesRegex(board.Failure, "'depth.pgm' is not TYPE-WALLCLOCK"):
                board.pace(source, os.path.join(tmp, "paced"), 6)


class ApplianceConfig(unittest.TestCase):
    def test_the_shipped_config_names_characters_and_a_next_button(self):
        import appliance
        config = os.path.join(SOURCE_DIR, "configs/mimic.toml")
        names = appliance.characters(config)
        self.assertGreaterEqual(len(names), 2)
        for name in names:
            self.assertTrue(os.path.isfile(os.path.join(SOURCE_DIR, "configs/characters",
                                                        name + ".toml")), name)
        line = appliance.next_character_line(config)
        with open(config) as f:
            self.assertIn(f"line = {line}", f.read())


if __name__ == "__main__":
    unittest.main()
