"""Result objects of bearing_cert: read-only views of the CLI's --json objects.

Every result wraps exactly the object the CLI prints with --json (rendered by
the same C++ code); ``to_dict()`` returns a copy of it. Keys are readable as
attributes or items; a quantity (an object with ``value`` and ``certified``,
docs/schema/README.md rule 3) is a :class:`Quantity`.
"""

import copy
import decimal
import html
import math

__all__ = [
    "Quantity",
    "Node",
    "Result",
    "CheckResult",
    "DesignResult",
    "CertifyResult",
    "ProveResult",
    "SimulationResult",
    "CampaignResult",
    "HardwareResult",
    "Trajectory",
]


def _is_quantity(x):
    return isinstance(x, dict) and "certified" in x and "value" in x


def _wrap(x):
    if _is_quantity(x):
        return Quantity(x)
    if isinstance(x, dict):
        return Node(x)
    if isinstance(x, list):
        return [_wrap(v) for v in x]
    return x


def _fmt(x):
    """A number with 10 significant digits, as the CLI's text prints it."""
    if x is None:
        return "n/a"
    if isinstance(x, bool) or not isinstance(x, (int, float)):
        return str(x)
    if isinstance(x, int):
        return str(x)
    if math.isinf(x):
        return "inf" if x > 0 else "-inf"
    return "%.10g" % x


def _fmt_bound(x, up):
    """One bound of an enclosure with 10 significant digits, rounded outward (as the CLI prints it)."""
    if x is None or isinstance(x, bool) or not isinstance(x, (int, float)) or math.isinf(x) or x == 0:
        return _fmt(x)
    ctx = decimal.Context(prec=10, rounding=decimal.ROUND_CEILING if up else decimal.ROUND_FLOOR)
    mantissa, e, exponent = format(ctx.plus(decimal.Decimal(x)), ".10g").partition("e")
    if "." in mantissa:
        mantissa = mantissa.rstrip("0").rstrip(".")
    return mantissa + e + exponent


def _fmt_enclosure(lower, upper):
    return "[%s, %s]" % (_fmt_bound(lower, False), _fmt_bound(upper, True))


class Quantity:
    """A quantity of the output contract.

    ``value`` is the floating-point estimate or measurement (None when it is
    not a finite number; ``note`` says why). When ``certified`` is True,
    ``[lower, upper]`` is a proven enclosure of the exact value (an infinite
    bound is ``-inf``/``inf``); otherwise ``lower`` and ``upper`` are None.
    """

    __slots__ = ("_d",)

    def __init__(self, d):
        self._d = d

    @property
    def value(self):
        return self._d.get("value")

    @property
    def certified(self):
        return bool(self._d.get("certified"))

    @property
    def lower(self):
        if not self.certified:
            return None
        x = self._d.get("lower")
        return -math.inf if x is None else x

    @property
    def upper(self):
        if not self.certified:
            return None
        x = self._d.get("upper")
        return math.inf if x is None else x

    @property
    def note(self):
        return self._d.get("note")

    def __getattr__(self, key):
        # Extra keys: label, for, method, residual, from, ...
        try:
            return _wrap(self._d[key])
        except KeyError:
            raise AttributeError(key) from None

    def __getitem__(self, key):
        return _wrap(self._d[key])

    def __contains__(self, x):
        """True when x is within the certified enclosure."""
        return self.certified and self.lower <= x <= self.upper

    def __float__(self):
        return math.nan if self.value is None else float(self.value)

    def to_dict(self):
        return copy.deepcopy(self._d)

    def __eq__(self, other):
        return isinstance(other, Quantity) and self._d == other._d

    def __repr__(self):
        if self.certified:
            return "Quantity(value=%s, certified %s)" % (_fmt(self.value), _fmt_enclosure(self.lower, self.upper))
        return "Quantity(value=%s, estimate)" % _fmt(self.value)

    def __str__(self):
        """As the CLI's text prints it: the estimate, then the enclosure rounded outward."""
        if self.certified:
            return "%s %s" % (_fmt(self.value), _fmt_enclosure(self.lower, self.upper))
        return "%s (estimate)" % _fmt(self.value)

    def _html_cells(self):
        enc = _fmt_enclosure(self.lower, self.upper) if self.certified else ""
        return "<td>%s</td><td>%s</td><td>%s</td>" % (
            html.escape(_fmt(self.value)),
            html.escape(enc),
            "certified" if self.certified else "estimate",
        )

    def _repr_html_(self):
        return "<table><tr><th>value</th><th>enclosure</th><th></th></tr><tr>%s</tr></table>" % self._html_cells()


class Node:
    """A JSON object: keys as attributes (``r.rigidity.verdict``) or items (``r["for"]``)."""

    __slots__ = ("_d",)

    def __init__(self, d):
        self._d = d

    def __getattr__(self, key):
        if key.startswith("__"):
            raise AttributeError(key)
        try:
            return _wrap(self._d[key])
        except KeyError:
            raise AttributeError("%s has no key %r" % (type(self).__name__, key)) from None

    def __getitem__(self, key):
        return _wrap(self._d[key])

    def __contains__(self, key):
        return key in self._d

    def __iter__(self):
        return iter(self._d)

    def __len__(self):
        return len(self._d)

    def keys(self):
        return self._d.keys()

    def items(self):
        return ((k, _wrap(v)) for k, v in self._d.items())

    def get(self, key, default=None):
        return _wrap(self._d[key]) if key in self._d else default

    def to_dict(self):
        return copy.deepcopy(self._d)

    def __dir__(self):
        return sorted(set(object.__dir__(self)) | {k for k in self._d if k.isidentifier()})

    def __repr__(self):
        return "%s(%s)" % (type(self).__name__, ", ".join(sorted(self._d)))


_VERDICT_COLOUR = {
    "verified": "#1a7f37",
    "refuted": "#cf222e",
    "inconclusive": "#9a6700",
    True: "#1a7f37",
    False: "#cf222e",
    None: "#9a6700",
}


def _badge(v):
    text = {True: "holds", False: "fails", None: "undecided"}.get(v, v) if not isinstance(v, str) else v
    colour = _VERDICT_COLOUR.get(v, "#57606a")
    return '<span style="color:%s;font-weight:bold">%s</span>' % (colour, html.escape(str(text)))


class Result(Node):
    """What one subcommand printed: the --json object, the text report, the exit status."""

    __slots__ = ("_text", "_exit_code", "_extra")
    command = None
    _verdict_path = ()  # the keys of the verdict in the object (none: no verdict)

    def __init__(self, d, text, exit_code, extra=None):
        Node.__init__(self, d)
        self._text = text
        self._exit_code = exit_code
        self._extra = extra  # what the subcommand writes beside its object (a trajectory, a parameters file)

    @property
    def text(self):
        """The CLI's text report (without --json)."""
        return self._text

    @property
    def exit_code(self):
        """The CLI's exit status for this result (0 success; certify/hardware: 1 refuted, 3 inconclusive)."""
        return self._exit_code

    @property
    def verdict(self):
        """The subcommand's verdict (see each result class), or None."""
        if not self._verdict_path:
            return None
        x = self._d
        for k in self._verdict_path:
            x = x[k]
        return x

    def quantities(self):
        """The top-level quantities, by key."""
        return {k: Quantity(v) for k, v in self._d.items() if _is_quantity(v)}

    def __str__(self):
        return self._text

    def __repr__(self):
        v = self.verdict
        return "<%s %s%s>" % (
            type(self).__name__,
            repr(self._d.get("name", "")),
            "" if v is None else ": " + str(v),
        )

    # Jupyter ---------------------------------------------------------------

    def _html_sections(self):
        return []

    def _repr_html_(self):
        name = self._d.get("name", "")
        v = self.verdict
        out = ['<div class="bearing-cert">']
        out.append(
            "<p><b>bearing-cert %s</b>%s</p>"
            % (html.escape(str(self._d.get("command", ""))), ": " + _badge(v) if v is not None else "")
        )
        if name:
            out.append("<p><i>%s</i></p>" % html.escape(name))
        for title, body in self._html_sections():
            out.append("<p><b>%s</b></p>%s" % (html.escape(title), body))
        q = self.quantities()
        if q:
            rows = "".join(
                "<tr><td><code>%s</code></td>%s</tr>" % (html.escape(k), x._html_cells()) for k, x in sorted(q.items())
            )
            out.append(
                "<details><summary>quantities (%d)</summary><table><tr><th>key</th><th>value</th>"
                "<th>enclosure</th><th></th></tr>%s</table></details>" % (len(q), rows)
            )
        out.append("</div>")
        return "".join(out)


def _verdict_table(entries, key="verdict", detail=None):
    if isinstance(entries, list):  # [{"name": ..., key: ...}, ...]
        entries = {e.get("name", str(i)): e for i, e in enumerate(entries)}
    rows = []
    for name, e in entries.items():
        extra = ""
        if detail:
            extra = "<td>%s</td>" % html.escape(str(detail(e)))
        rows.append("<tr><td><code>%s</code></td><td>%s</td>%s</tr>" % (html.escape(name), _badge(e.get(key)), extra))
    return "<table>%s</table>" % "".join(rows)


class CheckResult(Result):
    """``check``: bearing rigidity (exact) and the spectral quantities."""

    __slots__ = ()
    command = "check"
    _verdict_path = ("rigidity", "verdict")  # bearing rigidity: verified, refuted or inconclusive

    def _html_sections(self):
        r = self._d["rigidity"]
        return [("rigidity", "<p>%s (%s): %s</p>" % (_badge(r["verdict"]), html.escape(r.get("method", "")),
                                                     html.escape(r.get("reason", ""))))]


def _condition_detail(c):
    lhs, rhs = c.get("lhs", {}), c.get("rhs", {})
    return "%s %s %s" % (lhs.get("label", ""), c.get("relation", ""), rhs.get("label", ""))


class DesignResult(CheckResult):
    """``design``: the check keys plus the paper's conditions and thresholds for the gains."""

    __slots__ = ()
    command = "design"
    _verdict_path = ()

    def _html_sections(self):
        return CheckResult._html_sections(self) + [
            ("conditions", _verdict_table(self._d.get("conditions", {}), detail=_condition_detail))
        ]


class CertifyResult(DesignResult):
    """``certify``: every hypothesis of Theorem 2 or 4, and the conclusion."""

    __slots__ = ()
    command = "certify"
    _verdict_path = ("conclusion",)  # verified, refuted or inconclusive

    def _html_sections(self):
        return DesignResult._html_sections(self) + [
            ("claims (Theorem %s)" % self._d.get("theorem", "?"),
             _verdict_table(self._d.get("claims", {}), detail=lambda e: e.get("claim", "")))
        ]


class ProveResult(Result):
    """``prove``: the trajectory certificate; its verdict is the conclusion (all four claims)."""

    __slots__ = ()
    command = "prove"
    _verdict_path = ("conclusion",)  # verified, refuted or inconclusive

    def verdicts(self):
        """{name: verdict} of collision_avoided, converges, input_bounded and input_c1."""
        return {c["name"]: c["verdict"] for c in self._d["claims"]}

    def _html_sections(self):
        return [("claims (trajectory certificate, for %s)" % self._d.get("start_set", "p0"),
                 _verdict_table(self._d.get("claims", []), detail=lambda e: e.get("evidence", "")))]


class Trajectory:
    """The sampled trajectory of a simulation, as numpy arrays (one row per sample).

    ``t``, ``t_remaining``, ``s``, ``delta_norm``, ``u_norm``, ``min_distance``:
    shape (rows,); ``p``: (rows, d n), positions stacked col(p_1, ..., p_n);
    ``positions``: the same as (rows, n, d); ``u_agent``: (rows, n), each ``||u_i||``;
    ``phase``: "s" before t0 + T, "t" after.
    """

    def __init__(self, arrays, n, d):
        self.phase = list(arrays["phase"])
        for k in ("t", "t_remaining", "s", "p", "delta_norm", "u_agent", "u_norm", "min_distance"):
            setattr(self, k, arrays[k])
        self.n = n
        self.d = d

    @property
    def positions(self):
        return self.p.reshape(len(self.t), self.n, self.d)

    def __len__(self):
        return len(self.t)

    def __repr__(self):
        return "Trajectory(%d rows, n = %d, d = %d)" % (len(self.t), self.n, self.d)


class _Measured(Result):
    """A result of measurements (simulate, campaign): its verdict is its status, not a certificate."""

    __slots__ = ()
    _verdict_path = ("status",)

    @property
    def status(self):
        """"ok", "stopped early" or "failed" (simulate); "ok" when the campaign ran."""
        return self._d["status"]


class SimulationResult(_Measured):
    """``simulate``: measured figures and judgements (not certificates), and the trajectory."""

    __slots__ = ()
    command = "simulate"
    trajectory = property(lambda self: self._extra, doc="The sampled trajectory (a Trajectory), or None.")

    def judgements(self):
        """{name: True/False/None} of each measured judgement."""
        return {k: v["holds"] for k, v in self._d.get("judgements", {}).items()}

    def _html_sections(self):
        return [("judgements (from simulation)",
                 _verdict_table(self._d.get("judgements", {}), key="holds", detail=lambda e: e.get("claim", "")))]


class CampaignResult(_Measured):
    """``campaign``: Monte Carlo over admissible starts and the falsifier (see falsifier.exceeded)."""

    __slots__ = ()
    command = "campaign"

    def _html_sections(self):
        f = self._d.get("falsifier", {})
        return [("falsifier", "<p>exceeded: %s</p>" % _badge(f.get("exceeded")))]


class HardwareResult(Result):
    """``hardware``: gains for a robot profile, each requirement certified, validated on simulated robots."""

    __slots__ = ()
    command = "hardware"
    _verdict_path = ("certified",)  # the certificate of the requirements: verified, refuted or inconclusive

    ros2_params = property(lambda self: self._extra or "", doc="The ROS 2 parameters file ``hardware --out FILE.yaml`` writes.")

    def _html_sections(self):
        return [("requirements", _verdict_table(self._d.get("requirements", []), detail=lambda e: e.get("title", "")))]
