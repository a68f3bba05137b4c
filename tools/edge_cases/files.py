"""File cases: damaged and crafted result files (load, header, ``webmbs info``, ``export``)
and OS errors on writing (read-only folder, ``--out`` a file, a parent that is a file, a
full disk) for ``run``, ``demo``, ``export``, ``study`` and ``Results.save``."""

from __future__ import annotations

from edge_cases import Case, case

H = "h = base_header()\n"
#: name: code that leaves the crafted file at ``path``
CRAFTED = {
    "empty": "path = write('x.npz', '')",
    "truncated": "path = TMP / 'x.npz'\npath.write_bytes((FIX / 'base.npz').read_bytes()[:200])",
    "text": "path = write('x.npz', 'hello, not a zip')",
    "bare_npy": "path = TMP / 'x.npz'\nnp.save(TMP / 'a.npy', np.ones(3))\n"
    "(TMP / 'a.npy').rename(path)",
    "header_invalid_json": "path = craft('x.npz', header='{')",
    "header_missing": "path = craft('x.npz', header=None)",
    "header_number": "path = craft('x.npz', header='3')",
    "series_list": H + "h['series'] = []\npath = craft('x.npz', h)",
    "series_missing_array": H + "h['series']['ghost'] = {'unit': 'm', 'description': 'x', "
    "'axes': ['time']}\npath = craft('x.npz', h)",
    "series_entry_empty": H + "h['series']['psi'] = {}\npath = craft('x.npz', h)",
    "metadata_missing": H + "del h['metadata']\npath = craft('x.npz', h)",
    "metadata_list": H + "h['metadata'] = [1, 2]\npath = craft('x.npz', h)",
    "status_missing": H + "del h['status']\npath = craft('x.npz', h)",
    "status_number": H + "h['status'] = 5\npath = craft('x.npz', h)",
    "version_99": H + "h['version'] = 99\npath = craft('x.npz', h)",
    "topology_string": H + "h['metadata']['topology'] = 'x'\npath = craft('x.npz', h)",
    "topology_bad_segments": H + "t = h['metadata']['topology']\n"
    "t.update({k: [[0, 99]] * 2 for k in t if 'segment' in k})\npath = craft('x.npz', h)",
    "time_missing": "path = craft('x.npz', drop=('__time__',))",
    "time_2d": "a = base_arrays()\na['__time__'] = np.ones((3, 3))\n"
    "path = craft('x.npz', arrays=a)",
    "series_wrong_length": "a = base_arrays()\na['s:psi'] = np.ones(2)\n"
    "path = craft('x.npz', arrays=a)",
    "pickled_object": "a = base_arrays()\na['s:psi'] = np.array([{'a': 1}, None], dtype=object)\n"
    "path = craft('x.npz', arrays=a)",
    "declares_4gib": "path = huge_npz('x.npz', 4 * 2**30)",
    "declares_1tib": "path = huge_npz('x.npz', 2**40)",
    "declares_4gib_time": "path = huge_npz('x.npz', 4 * 2**30, '__time__')",
    "directory": "path = TMP / 'x.npz'\npath.mkdir()",
    "missing": "path = TMP / 'missing.npz'",
}
OPS = {
    "load": "wm.Results.load(path)",
    "header": "from webmbs.results.series import read_header\nread_header(path)",
    "info": "cli('info', path)",
    "export": "cli('export', path, '--format', 'ply', '--out', TMP / 'o.ply')",
}
CONTROL = H + (
    "h['metadata']['model'] = 'evil\\x1b[2J\\x1b]0;pwned\\x07\\r\\x08name'\n"
    "h['metadata']['model_description'] = 'line\\x1b[31mred'\n"
    "path = craft('x.npz', h)\nr = cli('info', path)\n"
    "bad = sorted({hex(ord(c)) for c in r.out if ord(c) < 32 and c not in '\\n\\t'})\n"
    "check(not bad, f'info printed raw control characters {bad}')\n"
)

ARGS = {
    "run": "cli('run', FIX / 'ok_model.py', '--t-end', '30', '--no-progress', '--out', {out})",
    "demo": "cli('demo', '--quick', '--out', {out})",
    "export": "cli('export', FIX / 'base.npz', '--format', 'ply', '--out', {out})",
    "study": "cli('study', SPEC, '--workers', '1', '--no-progress', '--out', {out})",
    "save": "wm.Results.load(FIX / 'base.npz').save({out})",
}
SPEC = (
    'SPEC = write(\'s.toml\', \'case = "cases_module.py:square"\\n[design]\\nkind = "grid"\\n'
    'points = 2\\n[parameters.x]\\nunit = "m"\\nlow = 1.0\\nhigh = 2.0\\n\')\n'
    "(TMP / 'cases_module.py').write_text((FIX / 'cases_module.py').read_text())\n"
)
#: OS fault: (setup, the --out argument, the word the error must name)
FAULTS = {
    "readonly_folder": ("ro = readonly(TMP / 'ro')\n", "ro / 'out'", "ro"),
    "out_is_file": ("f = write('taken', 'x')\n", "f", "taken"),
    "parent_is_file": ("f = write('taken', 'x')\n", "f / 'sub'", "taken"),
}


def crafted() -> list[Case]:
    out = []
    for name, make in CRAFTED.items():
        for op, code in OPS.items():
            out.append(
                case(
                    f"files/{name}/{op}",
                    make + "\n" + code,
                    ("x.npz", "missing.npz", "path"),
                    family=f"files/{op}",
                    note=f"a crafted results file ({name})",
                )
            )
    out.append(
        case(
            "files/control_characters/info",
            CONTROL,
            "x.npz",
            allow=("accepted",),
            note="escape control characters that info prints from a file",
        )
    )
    return out


def _target(command: str, out: str) -> str:
    """The path a command writes: export and save take a file, the others a folder."""
    if command == "export":
        return f"{out} / 'x.ply'" if out != "f" else "f"
    if command == "save":
        return f"{out} / 'x.npz'" if out != "f" else "f"
    return out


def os_errors() -> list[Case]:
    out = []
    for command, template in ARGS.items():
        for fault, (setup, target, word) in FAULTS.items():
            tgt = _target(command, target)
            if command == "save" and fault == "out_is_file":
                tgt = "f / 'x.npz'"
            code = (SPEC if command == "study" else "") + setup + template.format(out=tgt)
            out.append(
                case(
                    f"files/os/{command}_{fault}",
                    code,
                    (word,),
                    family="files/os",
                    note="OS errors name the path, exit 2",
                )
            )
        full = "with disk_full():\n    " if command == "save" else ""
        pre = "" if command == "save" else ", preexec=small_disk"
        code = (
            (SPEC if command == "study" else "")
            + full
            + template.format(
                out="TMP / 'full'" + (" / 'x.npz'" if command == "save" else "")
            ).replace(")", pre + ")", 1 if command != "save" else 0)
        )
        out.append(
            case(
                f"files/os/{command}_disk_full",
                code,
                ("full", "space", "large"),
                family="files/os",
                note="a full disk (RLIMIT_FSIZE)",
            )
        )
    return out


def cases() -> list[Case]:
    return crafted() + os_errors()
