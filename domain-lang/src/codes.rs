//! The long explanations of the front end's diagnostic codes (`keen explain E0209`, as
//! `rustc --explain`): what each code means, an example that raises it, and the fix.
//!
//! This table is the one source of the explanations: the command line prints them and
//! `docs/codes.md` is generated from it ([`render_markdown`]); a test checks that every code
//! the lexer, parser, lowering and validation emit has an entry, so a new code cannot ship
//! unexplained. Codes are stable: a retired code keeps its entry, marked [`Code::retired`],
//! so an old log still finds its meaning.

use crate::diagnostic::{did_you_mean, Severity};

/// One diagnostic code and its explanation.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Code {
    /// The code as diagnostics print it (`E0209`).
    pub code: &'static str,
    /// One line: what the diagnostic says.
    pub summary: &'static str,
    /// The long explanation (Markdown): the meaning, an example, the fix.
    pub explanation: &'static str,
    /// Error, warning, or note (E0190 is a note: it counts the errors left unshown).
    pub severity: Severity,
    /// No longer emitted (kept so that the code is never reused for another meaning).
    pub retired: bool,
}

impl Code {
    /// The explanation as `keen explain` prints it: the code and summary, then the text.
    pub fn render_text(&self) -> String {
        let kind = match self.severity {
            Severity::Error => "error",
            Severity::Warning => "warning",
            Severity::Note => "note",
        };
        let retired = if self.retired {
            " (retired: no longer emitted)"
        } else {
            ""
        };
        format!(
            "{kind}[{}]: {}{retired}\n\n{}\n",
            self.code,
            self.summary,
            self.explanation.trim_end()
        )
    }
}

/// The entry of `code` (case-insensitive: `e0209` finds `E0209`).
pub fn find(code: &str) -> Option<&'static Code> {
    CODES
        .iter()
        .find(|c| c.code.eq_ignore_ascii_case(code.trim()))
}

/// The known code nearest to an unknown one (`E209` → `E0209`, `W0416` → `W0415`), for a
/// did-you-mean.
///
/// Codes are numbers, so nearness is numeric: the same letter, the fewest digits changed,
/// then the closest number (edit distance alone ties `W0416` with every `W041x`).
pub fn suggest(code: &str) -> Option<&'static str> {
    let wanted = code.trim().to_ascii_uppercase();
    let digits_of = |s: &str| -> Option<(char, String)> {
        let mut chars = s.chars();
        let letter = chars.next()?;
        let digits: String = chars.collect();
        (!digits.is_empty() && digits.len() <= 4 && digits.bytes().all(|b| b.is_ascii_digit()))
            .then(|| (letter, format!("{digits:0>4}")))
    };
    let Some((letter, digits)) = digits_of(&wanted) else {
        return did_you_mean(&wanted, CODES.iter().map(|c| c.code));
    };
    let number = |d: &str| d.parse::<i64>().unwrap_or(0);
    CODES
        .iter()
        .filter(|c| c.code.starts_with(letter))
        .map(|c| {
            let changed = c.code[1..]
                .bytes()
                .zip(digits.bytes())
                .filter(|(a, b)| a != b)
                .count();
            (
                changed,
                (number(&c.code[1..]) - number(&digits)).abs(),
                c.code,
            )
        })
        .filter(|&(changed, _, _)| changed <= 2)
        .min()
        .map(|(_, _, code)| code)
}

/// `docs/codes.md`: every code with its explanation, in table order.
pub fn render_markdown() -> String {
    let mut out = String::from(
        "# Diagnostic codes\n\n\
         <!-- Generated from domain-lang/src/codes.rs (`keen explain --markdown > docs/codes.md`); \
         do not edit by hand: tests/cli_explain.rs checks that it is current. -->\n\n\
         Every code the DDL.3 front end reports (`keen check`, `keen plan`), with what it means, \
         an example and the fix; `keen explain CODE` prints one of them. Codes are stable: a \
         retired code is never reused. E00xx are lexical, E01xx syntax, E02xx/W02xx name \
         resolution and typing, E04xx/W04xx the checks of a loaded domain and problem.\n\n\
         | code | summary |\n|---|---|\n",
    );
    for c in CODES {
        let retired = if c.retired { " (retired)" } else { "" };
        out.push_str(&format!(
            "| [{0}](#{1}) | {2}{retired} |\n",
            c.code,
            c.code.to_ascii_lowercase(),
            c.summary.replace('|', "\\|")
        ));
    }
    for c in CODES {
        let retired = if c.retired { " (retired)" } else { "" };
        out.push_str(&format!(
            "\n## {}\n\n*{}*{retired}\n\n{}\n",
            c.code,
            c.summary,
            c.explanation.trim_end()
        ));
    }
    out
}

const fn error(code: &'static str, summary: &'static str, explanation: &'static str) -> Code {
    Code {
        code,
        summary,
        explanation,
        severity: Severity::Error,
        retired: false,
    }
}

const fn warning(code: &'static str, summary: &'static str, explanation: &'static str) -> Code {
    Code {
        code,
        summary,
        explanation,
        severity: Severity::Warning,
        retired: false,
    }
}

const fn retired(mut c: Code) -> Code {
    c.retired = true;
    c
}

/// Every code, in numeric order within each group (lexical, syntax, lowering, validation).
pub static CODES: &[Code] = &[
    error(
        "E0001",
        "a character that starts no token",
        r#"The lexer met a character that begins no token of DDL.3 (a `$`, a `#`, a typographic
quote, a letter outside ASCII in a name). The lexer does not stop: it skips the character and
goes on, so every such character of the file is reported in one run.

Example:

```ddl
VALUE At(?x) [1, 10] $
```

Fix: delete the character, or replace it with the ASCII one meant (`"` for `“`, `-` for `–`)."#,
    ),
    error(
        "E0002",
        "unterminated block comment",
        r#"A `/*` comment has no closing `*/` before the end of the file, so everything after it
would be a comment. Block comments do not nest.

Example:

```ddl
/* the rover's base
DOMAIN ROVER { ... }
```

Fix: close the comment with `*/` where it should end, or use `//` line comments."#,
    ),
    warning(
        "W0001",
        "a no-break space (U+00A0) between tokens",
        r#"A no-break space, usually pasted from a word processor or a web page, separates two
tokens. It is read as white space, as PLATINUm's lexer does, so the file means what it looks
like; the warning says the file holds a character other tools may not accept.

Example (the space after `VALUE` is U+00A0):

```ddl
VALUE At(?x) [1, 10]
```

Fix: replace it with an ordinary space (`sed -i 's/\xc2\xa0/ /g' file.ddl`)."#,
    ),
    error(
        "E0100",
        "expected one thing, found another",
        r#"The parser expected a token (a name, a `(`, a range, a keyword that starts an item)
and found another. The message names both; the parser then recovers at the next `;`, `}` or
item keyword, so later errors of the file are reported too.

Example:

```ddl
TEMPORAL_MODULE temporal_module = 0, 100, 100;
```

Fix: write what the message expects; here the horizon is a range:
`TEMPORAL_MODULE temporal_module = [0, 100], 100;`. docs/ddl3.md §2 has the grammar."#,
    ),
    error(
        "E0101",
        "missing `;`",
        r#"A statement (a token, a relation, a constraint, a `MEETS` element, a parameter type, a
component) must end with `;`.

Example:

```ddl
MEETS {
    GoingTo(?x1, ?y1)
}
```

Fix: add the `;` where the message points: `GoingTo(?x1, ?y1);`."#,
    ),
    error(
        "E0102",
        "unclosed `{`",
        r#"A block opened with `{` (a domain, a problem, a component type, a `MEETS` block, a
synchronization rule) is not closed before the end of the file.

Example:

```ddl
DOMAIN ROVER {
    TEMPORAL_MODULE temporal_module = [0, 100], 100;
```

Fix: add the missing `}`; the label shows the `{` it belongs to."#,
    ),
    error(
        "E0103",
        "unknown relation keyword",
        r#"A temporal relation names no relation of DDL.3. The relations are those of
docs/ddl3.md §4 (`MEETS`, `BEFORE`, `DURING`, `CONTAINS`, `STARTS-AT`, `END-START`, …); the
message suggests the nearest one.

Example:

```ddl
cd0 BEFOR [0, +INF] cd1;
```

Fix: spell the relation as listed: `cd0 BEFORE [0, +INF] cd1;`."#,
    ),
    error(
        "E0104",
        "unknown component type kind",
        r#"A `COMP_TYPE` names a kind that does not exist. The kinds are
`SingletonStateVariable`, `SimpleGroundStateVariable`, `RenewableResource` and
`ConsumableResource`.

Example:

```ddl
COMP_TYPE SingletonVariable RobotBaseType (At(), GoingTo()) { ... }
```

Fix: use one of the four kinds: `COMP_TYPE SingletonStateVariable RobotBaseType …`."#,
    ),
    error(
        "E0105",
        "unknown parameter type kind",
        r#"A `PAR_TYPE` names a kind that does not exist. The kinds are `NumericParameterType`
(an integer range) and `EnumerationParameterType` (a set of symbols).

Example:

```ddl
PAR_TYPE IntegerParameterType coordinate = [-20, 20];
```

Fix: `PAR_TYPE NumericParameterType coordinate = [-20, 20];`."#,
    ),
    error(
        "E0106",
        "unknown timeline kind",
        r#"A timeline in a `COMPONENT` is introduced by a kind that does not exist. The kinds
are `FLEXIBLE`, `BOUNDED`, `ESTA_LIGHT` and `ESTA_LIGHT_MAX_CONSUMPTION` (keen plans all of
them alike).

Example:

```ddl
COMPONENT RobotBase { FLEX robot_base(functional) } : RobotBaseType;
```

Fix: `COMPONENT RobotBase { FLEXIBLE robot_base(functional) } : RobotBaseType;`."#,
    ),
    error(
        "E0107",
        "wrong number of resource arguments",
        r#"A resource type takes a fixed number of numbers: `RenewableResource T (capacity)`,
`ConsumableResource T (min, max)` or `ConsumableResource T (min, max, initial)`.

Example:

```ddl
COMP_TYPE RenewableResource PowerType (0, 10)
```

Fix: give the capacity alone, `COMP_TYPE RenewableResource PowerType (10)`, or declare a
consumable resource if a level between bounds was meant."#,
    ),
    error(
        "E0108",
        "`AT` without exactly three ranges",
        r#"A problem token's `AT` gives three windows: its start, its end and its duration, in
this order.

Example:

```ddl
f0 <fact> RobotBase.robot_base.At(?x, ?y) AT [0, 0] [1, +INF];
```

Fix: give all three: `AT [0, 0] [1, +INF] [1, +INF]`."#,
    ),
    error(
        "E0109",
        "misplaced `DOMAIN` / `PROBLEM`",
        r#"A file holds a domain, a domain followed by a problem, or a problem. Two domains, a
problem before its domain, or anything else at the top level is rejected.

Example:

```ddl
PROBLEM P (DOMAIN ROVER) { ... }
DOMAIN ROVER { ... }
```

Fix: put the domain first, or keep domain and problem in two files (`--domain`,
`--problem`)."#,
    ),
    error(
        "E0110",
        "problem relation without a left label",
        r#"In a synchronization rule a relation without left label relates the trigger; a
problem has no trigger, so each of its relations names both tokens.

Example:

```ddl
g1 <goal> Camera.camera.TakingPicture(?f) AT [0, +INF] [1, +INF] [1, +INF];
BEFORE [0, +INF] g2;
```

Fix: name the left token: `g1 BEFORE [0, +INF] g2;`."#,
    ),
    Code {
        code: "E0190",
        summary: "too many errors",
        explanation: r#"A note, not an error of its own: the file has more syntax errors than
are shown (at most 100). The rest are counted in the note, not printed, since after that many
the later ones are mostly consequences of the first.

Example: a file that is not DDL.3 at all (a PDDL domain, a binary file) passed as `--domain`.

Fix: fix the first errors shown and run again; check that the right file was given."#,
        severity: Severity::Note,
        retired: false,
    },
    error(
        "E0200",
        "no `TEMPORAL_MODULE`",
        r#"A domain must declare its time line: `TEMPORAL_MODULE name = [origin, horizon],
points;`. Without it there is no horizon to plan within.

Example:

```ddl
DOMAIN ROVER {
    PAR_TYPE NumericParameterType coordinate = [-20, 20];
    ...
}
```

Fix: add `TEMPORAL_MODULE temporal_module = [0, 100], 100;` to the domain."#,
    ),
    error(
        "E0201",
        "more than one `TEMPORAL_MODULE`",
        r#"A domain has one time line; a second `TEMPORAL_MODULE` would leave the horizon
ambiguous.

Example:

```ddl
TEMPORAL_MODULE temporal_module = [0, 100], 100;
TEMPORAL_MODULE long = [0, 1000], 1000;
```

Fix: keep one."#,
    ),
    error(
        "E0202",
        "number too large (beyond ±10^15)",
        r#"Numbers are integers within ±10^15, so that sums of bounds in the temporal networks
cannot overflow. Unbounded quantities are written `INF` / `+INF` / `-INF`, not as a large
number.

Example:

```ddl
VALUE Idle() [1, 9999999999999999]
```

Fix: write `[1, +INF]` for no upper bound, or scale the time unit down."#,
    ),
    error(
        "E0203",
        "empty interval: lower bound above upper bound",
        r#"An interval `[l, u]` (a duration, a window, a relation's bounds, a parameter range)
with `l > u` contains nothing.

Example:

```ddl
VALUE <u> GoingTo(?x, ?y) [20, 10]
```

Fix: swap the bounds, `[10, 20]`."#,
    ),
    error(
        "E0204",
        "invalid duration bounds (negative or infinite minimum)",
        r#"A value's duration is at least zero and its minimum finite: a negative duration means
nothing, and an infinite minimum would mean a token that never ends.

Example:

```ddl
VALUE Charging() [-5, 10]
```

Fix: give a minimum of zero or more: `[0, 10]`, or `[1, +INF]` for an open duration."#,
    ),
    error(
        "E0205",
        "invalid temporal module (infinite or reversed horizon)",
        r#"The temporal module's origin and horizon are finite and ordered: the planner places
every token within `[origin, horizon]`, and the resolution (`points`) is not negative. The
same code marks `INF` wherever a number must be finite (a resource's capacity or bounds).

Example:

```ddl
TEMPORAL_MODULE temporal_module = [0, +INF], 100;
```

Fix: give a finite horizon after the origin: `[0, 1000]`."#,
    ),
    error(
        "E0206",
        "duplicate definition",
        r#"Two definitions share a name in the same scope: two parameter types, two component
types, two components, two values of one type, two timelines of a component, two token labels
of a rule or a problem. The note points at the first definition.

Example:

```ddl
PAR_TYPE NumericParameterType coordinate = [-20, 20];
PAR_TYPE NumericParameterType coordinate = [0, 100];
```

Fix: rename or delete one of them."#,
    ),
    error(
        "E0207",
        "unknown parameter type",
        r#"A value's signature names a parameter type that no `PAR_TYPE` declares. The message
suggests the nearest declared name.

Example:

```ddl
PAR_TYPE NumericParameterType coordinate = [-20, 20];
COMP_TYPE SingletonStateVariable BaseType (At(coordinates)) { ... }
```

Fix: use the declared name (`At(coordinate)`), or declare the type."#,
    ),
    error(
        "E0208",
        "parameters on a `SimpleGroundStateVariable` value",
        r#"A `SimpleGroundStateVariable`'s values are ground: they take no parameters. Only a
`SingletonStateVariable`'s values have parameters.

Example:

```ddl
COMP_TYPE SimpleGroundStateVariable BaseType (At(coordinate)) { ... }
```

Fix: declare the type `SingletonStateVariable`, or drop the parameters."#,
    ),
    error(
        "E0209",
        "unknown value",
        r#"A value is named (in a `MEETS` block, a synchronization's trigger or target, a problem
token) that the component type does not declare. The message suggests the nearest declared
value.

Example:

```ddl
COMP_TYPE SingletonStateVariable BaseType (At(), GoingTo()) {
    VALUE At() [1, +INF]
    MEETS { Goingto(); }
    ...
}
```

Fix: spell the value as declared (`GoingTo();`), or add it to the type's signatures."#,
    ),
    error(
        "E0210",
        "wrong number of parameters",
        r#"A value is used with another number of parameters than its signature declares.

Example:

```ddl
COMP_TYPE SingletonStateVariable BaseType (At(coordinate, coordinate), ...) {
    VALUE At(?x) [1, +INF]
    ...
}
```

Fix: give one variable per parameter of the signature: `VALUE At(?x, ?y)`."#,
    ),
    error(
        "E0211",
        "binding in a `VALUE` head",
        r#"The head of a `VALUE` block (in a component type or a synchronization trigger)
declares the value's parameter variables; it cannot fix them to a value, since the block
describes every token of the value.

Example:

```ddl
VALUE At(?x = 3, ?y) [1, +INF]
```

Fix: write the variable bare and constrain it where it matters (a synchronization rule or the
problem): `VALUE At(?x, ?y)`, then `?x = 3;` in the rule that needs it."#,
    ),
    error(
        "E0212",
        "contradictory flags (`<u, c>`, `<!, ?>`, `<fact, goal>`)",
        r#"Two flags of one token say opposite things: uncontrollable and controllable, a new
token and an existing one, a fact and a goal.

Example:

```ddl
cd0 <!, ?> Window.channel.Visible();
```

Fix: keep the flag meant: `<!>` for a token the planner adds, `<?>` for one that must already
be there, no flag for either."#,
    ),
    error(
        "E0213",
        "unknown component type",
        r#"A `COMPONENT` instantiates a type that no `COMP_TYPE` declares. The message suggests
the nearest declared type.

Example:

```ddl
COMPONENT RobotBase { FLEXIBLE robot_base(functional) } : RobotBasetype;
```

Fix: name the declared type (`RobotBaseType`)."#,
    ),
    error(
        "E0214",
        "unknown parameter variable",
        r#"A constraint names a variable that neither the value's head nor any token of the rule
(or problem) declares, so it constrains nothing.

Example:

```ddl
VALUE GoingTo(?x, ?y) [10, 20]
MEETS {
    At(?x1, ?y1);
    ?x1 = ?z;
}
```

Fix: use a declared variable (`?x1 = ?x;`); the message suggests the nearest one."#,
    ),
    error(
        "E0215",
        "constraint relates parameters of different successors",
        r#"In a `MEETS` block each successor is one alternative transition; a constraint is
attached to the transitions whose scope holds all its variables. A constraint over the
variables of two different successors belongs to no transition, since only one successor
follows a token.

Example:

```ddl
VALUE At(?x) [1, +INF]
MEETS {
    GoingTo(?a);
    Charging(?b);
    ?a = ?b;
}
```

Fix: constrain each successor against the value's own parameters (`?a != ?x;`), not against
each other."#,
    ),
    error(
        "E0216",
        "type mismatch in a parameter constraint",
        r#"A constraint compares parameters of incompatible types: a numeric parameter with an
enumeration, two enumerations of different types, or an enumeration in arithmetic or with
`<`/`>` (enumerations support `=` and `!=` only).

Example:

```ddl
PAR_TYPE EnumerationParameterType location = { base, rock };
PAR_TYPE NumericParameterType coordinate = [-20, 20];
...
?l = ?x;   // ?l: location, ?x: coordinate
```

Fix: compare parameters of one type, or symbols of the variable's own enumeration."#,
    ),
    error(
        "E0217",
        "numeric value outside its parameter type",
        r#"A number bound to a parameter lies outside the parameter type's range, so no token
can have it.

Example:

```ddl
PAR_TYPE NumericParameterType coordinate = [-20, 20];
...
?x0 = 50;   // ?x0: coordinate
```

Fix: use a value within the range, or widen the `PAR_TYPE`."#,
    ),
    error(
        "E0218",
        "symbol not in the enumeration type",
        r#"A symbol bound to (or compared with) an enumeration parameter is not one of the
type's symbols. The message suggests the nearest one.

Example:

```ddl
PAR_TYPE EnumerationParameterType location = { base, rock };
...
?l = Rock;
```

Fix: use a declared symbol (`?l = rock;`), or add it to the enumeration."#,
    ),
    error(
        "E0219",
        "unknown component",
        r#"A token (a synchronization target, a problem token) or a `SYNCHRONIZE` names a
component that no `COMPONENT` declares. The message suggests the nearest declared one.

Example:

```ddl
COMPONENT RobotBase { FLEXIBLE robot_base(functional) } : RobotBaseType;
...
f0 <fact> Robotbase.robot_base.At(?x, ?y) AT [0, 0] [1, +INF] [1, +INF];
```

Fix: name the declared component (`RobotBase.robot_base.At(…)`)."#,
    ),
    error(
        "E0220",
        "unknown timeline",
        r#"A token or a `SYNCHRONIZE` names a timeline that its component does not have.

Example:

```ddl
COMPONENT RobotBase { FLEXIBLE robot_base(functional) } : RobotBaseType;
...
SYNCHRONIZE RobotBase.base { ... }
```

Fix: name one of the component's timelines (`RobotBase.robot_base`)."#,
    ),
    error(
        "E0221",
        "unknown token label",
        r#"A relation names a label that no token of the same rule (or problem) declares.

Example:

```ddl
VALUE _TakePicture() {
    cd0 <?> Window.channel.Visible();
    DURING [0, +INF] [0, +INF] cd1;
}
```

Fix: relate a declared token (`cd0`), or declare the token the relation means."#,
    ),
    error(
        "E0222",
        "wrong number of relation bounds",
        r#"Each relation takes a fixed number of bound pairs: none for `MEETS`, `EQUALS`,
`STARTS-AT`, …; one for `BEFORE`, `AFTER`, `OVERLAPS`, `END-START`, …; two for `DURING`,
`CONTAINS`, … (docs/ddl3.md §4 has the table).

Example:

```ddl
DURING [0, +INF] cd0;
```

Fix: give the bounds the relation takes: `DURING [0, +INF] [0, +INF] cd0;`."#,
    ),
    error(
        "E0223",
        "`AT` window inside a synchronization",
        r#"`AT` fixes a token's windows on the time line; it belongs to problem tokens. A
synchronization rule places its targets relative to the trigger, with relations.

Example:

```ddl
VALUE _TakePicture() {
    cd0 <?> Window.channel.Visible() AT [0, 50] [0, 100] [1, +INF];
}
```

Fix: drop the `AT` and relate the target to the trigger (`DURING [0, +INF] [0, +INF] cd0;`),
or state the window in the problem."#,
    ),
    error(
        "E0224",
        "invalid resource arguments",
        r#"A resource's numbers are out of their range: a negative capacity, a `min` above the
`max`, or an initial level outside `[min, max]`.

Example:

```ddl
COMP_TYPE ConsumableResource BatteryType (0, 100, 150)
```

Fix: give an initial level within `[min, max]` (`(0, 100, 80)`), or omit it (the maximum is
the default)."#,
    ),
    error(
        "E0225",
        "unsupported constraint form (`INF`, a coefficient on a symbol, …)",
        r#"Parameter constraints are linear over numeric parameters and `=` / `!=` over
enumerations. `INF` in a constraint, a coefficient on a symbol, or an enumeration in a sum
have no meaning.

Example:

```ddl
?x <= INF;
```

Fix: drop the constraint (a parameter is always within its type's range), or write a linear
one with finite numbers (`?x <= 20;`)."#,
    ),
    error(
        "E0226",
        "constraint without variables that never holds",
        r#"A constraint between constants alone is false, so the rule (or the value's
transitions) it belongs to can never apply. It is usually a variable whose `?` was forgotten
or a symbol compared with a symbol.

Example:

```ddl
1 = 2;
```

Fix: write the variable meant (`?x = 2;`), or delete the constraint."#,
    ),
    error(
        "E0227",
        "the problem names another domain",
        r#"A problem says which domain it is for (`PROBLEM P (DOMAIN D)`); the domain loaded
with it has another name, so the problem is probably paired with the wrong file.

Example:

```ddl
DOMAIN ROVER_P2_F10 { ... }
PROBLEM ROVER_P1 (DOMAIN ROVER_P1_F0) { ... }
```

Fix: pass the problem's own domain file, or correct the name in the problem's header."#,
    ),
    error(
        "E0228",
        "problem token flagged neither `<fact>` nor `<goal>`",
        r#"Every token of a problem is a fact (it holds, as stated) or a goal (the plan must
achieve it). A token without either flag says neither.

Example:

```ddl
f0 RobotBase.robot_base.At(?x, ?y) AT [0, 0] [1, +INF] [1, +INF];
```

Fix: flag it: `f0 <fact> RobotBase.robot_base.At(…)` or `<goal>`."#,
    ),
    error(
        "E0229",
        "problem variable used with two incompatible types",
        r#"A problem's variables are shared between its tokens: a variable used by two tokens
is one value. Used once as a numeric parameter and once as an enumeration (or two different
enumerations), it can have no value.

Example:

```ddl
g1 <goal> Camera.camera.TakingPicture(?f, ?x, ?y, ?pan, ?tilt) AT ...;
g2 <goal> Rover.nav.At(?f) AT ...;   // ?f: a file id there, a location here
```

Fix: use two variables."#,
    ),
    error(
        "E0230",
        "conflicting bindings of a problem variable",
        r#"A problem variable is bound twice to different values (inline and by a separate
`?x = …;`, or by two statements), so no token can satisfy both.

Example:

```ddl
f0 <fact> RobotBase.robot_base.At(?x0 = 0, ?y0) AT [0, 0] [1, +INF] [1, +INF];
?x0 = 5;
```

Fix: keep one binding."#,
    ),
    error(
        "E0231",
        "relation in a problem without a left label",
        r#"The lowering's side of E0110: a relation of a problem must name its left token, as
a problem has no trigger for an omitted label to stand for.

Example:

```ddl
PROBLEM P (DOMAIN D) {
    g1 <goal> Camera.camera.CamIdle() AT [0, +INF] [1, +INF] [1, +INF];
    BEFORE [0, +INF] g1;
}
```

Fix: name both tokens: `g0 BEFORE [0, +INF] g1;`."#,
    ),
    error(
        "E0232",
        "the input holds no `DOMAIN` / no `PROBLEM` block",
        r#"A domain file holds no `DOMAIN` block, or a problem file no `PROBLEM` block (an empty
file, a file of comments, or the two files passed in the wrong order).

Example: `keen plan --domain rover.pdl --problem rover.ddl`.

Fix: pass the domain with `--domain` and the problem with `--problem`; a file may also hold
both, domain first."#,
    ),
    error(
        "E0233",
        "a constraint on one numeric variable that no value of its type satisfies",
        r#"A constraint over a single numeric variable excludes every value of the variable's
type, so the token (or rule) can never exist. The message gives the type's range.

Example:

```ddl
COMP_TYPE RenewableResource PowerType (10)
...
cd0 <!> Power.bus.REQUIREMENT(?amount);
?amount >= 11;
```

Fix: relax the constraint into the range (`?amount >= 5;`), or widen the type (a larger
capacity)."#,
    ),
    warning(
        "W0201",
        "`<c>` on a value named with a leading `_`: the flag wins",
        r#"A leading `_` in a value's name (`_GoingTo`) makes it uncontrollable, as in PLATINUm;
an explicit `<c>` on its `VALUE` head says controllable. The flag is the more explicit of the
two and wins; the warning says the two disagree.

Example:

```ddl
VALUE <c> _GoingTo(?x, ?y) [10, 20]
```

Fix: drop the `<c>` if nature decides the duration, or the `_` if the controller does."#,
    ),
    warning(
        "W0202",
        "unknown flag, ignored",
        r#"A flag that means nothing where it stands is ignored: a misspelt flag, or a flag on a
synchronization's trigger (`VALUE <u> V()` inside `SYNCHRONIZE`), where controllability is not
declared (it belongs to the component type).

Example:

```ddl
cd0 <new> Arm.arm.Stowed();
```

Fix: use a flag of DDL.3 (`<!>`, `<?>`, `<u>`, `<c>`, `<fact>`, `<goal>`), or delete it."#,
    ),
    warning(
        "W0203",
        "value declared without a `VALUE` block",
        r#"A value of a component type's signature has no `VALUE` block. It gets duration
`[1, +INF]` and no successor, so a token of it can only end its timeline; usually the block
was forgotten.

Example:

```ddl
COMP_TYPE SingletonStateVariable BaseType (At(), GoingTo()) {
    VALUE At() [1, +INF]
    MEETS { GoingTo(); }
}
```

Fix: add the block (`VALUE GoingTo() [10, 20] MEETS { At(); }`), or drop the value from the
signature."#,
    ),
    warning(
        "W0204",
        "constraint without variables that always holds",
        r#"A constraint between constants alone is true and constrains nothing; it is usually a
variable whose `?` was forgotten.

Example:

```ddl
2 = 2;
```

Fix: write the variable meant, or delete the constraint."#,
    ),
    warning(
        "W0205",
        "a second `PROBLEM` / a `DOMAIN` block in the problem input, ignored",
        r#"The problem input holds more than one problem, or a domain as well: only the first
problem is read, the rest is ignored.

Example: `keen plan --domain d.ddl --problem both.ddl`, where `both.ddl` holds the domain and
the problem.

Fix: pass the file once (`keen plan --domain both.ddl`), or keep one problem per file."#,
    ),
    warning(
        "W0206",
        "a parameter variable repeated in a `VALUE` head or a `MEETS` successor, ignored",
        r#"A variable appears twice in one `VALUE` head (or twice, over two types, in one
`MEETS` successor). The name stays the first parameter's; the repetition is an unnamed
parameter, as PLATINUm reads it, not an equality. Such domains load, so that PLATINUm's files
plan as they do there.

Example:

```ddl
VALUE Moving(?x, ?x) [10, 20]
```

Fix: name each parameter (`Moving(?from, ?to)`) and write the equality if one was meant
(`?from = ?to;` in a rule)."#,
    ),
    warning(
        "W0207",
        "unknown timeline tag, ignored",
        r#"A timeline's tag (the names in parentheses after it) is none of those keen reads
(`uncontrollable`, `external`, `trex_external`, `trex_internal`, `dispatch_asap`,
`trex_internal_dispatch_asap`, `primitive`, `functional`) and is ignored: the timeline is
planned and controllable.

Example:

```ddl
COMPONENT RobotBase { FLEXIBLE robot_base(extrenal) } : RobotBaseType;
```

Fix: spell the tag meant (docs/ddl3.md, "Timeline tags"), or delete it."#,
    ),
    warning(
        "W0208",
        "`trex_external` on a timeline whose type a planned timeline shares",
        r#"Controllability belongs to a value of a type. A `trex_external` timeline makes its
type's bounded values uncontrollable, so another timeline of the same type, planned without the
tag, gets uncontrollable activities too: the conservative reading (a plan dynamically
controllable with more of nature's choices is so with fewer).

Example:

```ddl
COMPONENT Rover1 { FLEXIBLE nav(trex_external) } : RoverType;
COMPONENT Rover2 { FLEXIBLE nav(primitive) } : RoverType;
```

Fix: give the two timelines types of their own if only one is uncertain, or tag both."#,
    ),
    warning(
        "W0209",
        "contradictory timeline tags: the one leaving more to nature wins",
        r#"A timeline has tags that say opposite things (`trex_internal` with `trex_external`,
`uncontrollable` with `functional`). The reading with the most uncertainty wins: external,
then `trex_external`.

Example:

```ddl
COMPONENT Arm { FLEXIBLE arm(trex_internal, trex_external) } : ArmType;
```

Fix: keep the tag meant."#,
    ),
    warning(
        "W0210",
        "a timeline tag on a resource, ignored",
        r#"A resource is always planned and its activities controllable, as PLATINUm reads it
(it reads no tag on a resource): a tag that would make it external or uncontrollable is
ignored.

Example:

```ddl
COMPONENT Battery { ESTA_LIGHT_MAX_CONSUMPTION energy(trex_external) } : BatteryType;
```

Fix: delete the tag, or `primitive`."#,
    ),
    error(
        "E0402",
        "a goal's value cannot be reached on its timeline from the timeline's facts",
        r#"No path of transitions (`MEETS` successors) leads from the values of a timeline's
facts to the value of a goal on it, so no plan can achieve the goal. The check follows the
successions, not the durations or parameters.

Example:

```ddl
VALUE Idle() [1, +INF] MEETS { Busy(); }
VALUE Busy() [1, 10] MEETS { Idle(); }
VALUE Broken() [1, +INF]
...
f0 <fact> Machine.m.Idle() AT [0, 0] [1, +INF] [1, +INF];
g0 <goal> Machine.m.Broken() AT [0, +INF] [1, +INF] [1, +INF];
```

Fix: add the missing transition (`MEETS { Busy(); Broken(); }`), or correct the goal or the
facts."#,
    ),
    error(
        "E0406",
        "a synchronization target flagged `<!>` on an external timeline",
        r#"An external timeline (tagged `uncontrollable` or `external`) is given by its
observations; the planner never adds a token there. A target flagged `<!>` (a new token) on
it can never be made.

Example:

```ddl
cd0 <!> Window.channel.Visible();   // Window.channel is external
```

Fix: flag it `<?>`: the rule needs an observation to unify with."#,
    ),
    error(
        "E0409",
        "the problem's windows, durations and relations contradict each other",
        r#"The facts' and goals' `AT` windows, their values' durations and the problem's
relations admit no time assignment at all, so there is no plan whatever the planner does. The
message names the constraints of the contradiction.

Example:

```ddl
g1 <goal> Camera.camera.TakingPicture(...) AT [0, 10] [1, +INF] [10, 20];
g2 <goal> Communication.communication.Communicating(?f) AT [0, 5] [1, +INF] [1, +INF];
g1 BEFORE [0, +INF] g2;   // g2 must start by 5, after g1 ends, at 10 or later
```

Fix: widen a window or relax a relation among those named."#,
    ),
    error(
        "E0410",
        "a cycle of zero-duration values with no way out",
        r#"Values whose duration is zero (`[0, 0]`) succeed each other in a cycle that has no transition
to any other value: a timeline entering it can never advance in time.

Example:

```ddl
VALUE A() [0, 0] MEETS { B(); }
VALUE B() [0, 0] MEETS { A(); }
```

Fix: give one of the values a positive maximum duration, or a successor outside the cycle."#,
    ),
    error(
        "E0411",
        "a fact's or goal's duration window excludes every duration of its value",
        r#"The third `AT` window (the duration) of a fact or goal does not meet the duration
bounds of its value, so no token can satisfy both.

Example:

```ddl
VALUE <u> GoingTo(?x, ?y) [10, 20]
...
g0 <goal> RobotBase.robot_base.GoingTo(?x, ?y) AT [0, +INF] [1, +INF] [30, 40];
```

Fix: give a duration window that meets the value's bounds (`[10, 20]`, or `[1, +INF]`)."#,
    ),
    error(
        "E0412",
        "a fact's (or observation's) start or end window lies outside `[origin, horizon]`",
        r#"A fact holds as stated, so its window must have a point on the time line; PLATINUm
rejects such problems too. (A goal there is W0412.)

Example:

```ddl
TEMPORAL_MODULE temporal_module = [0, 100], 100;
...
f0 <fact> Machine.m.Idle() AT [150, 150] [1, +INF] [1, +INF];
```

Fix: move the window into `[origin, horizon]`, or extend the horizon."#,
    ),
    error(
        "E0413",
        "two observations of an external timeline overlap",
        r#"The tokens of a timeline follow one another; two observations of an external
timeline whose windows make them overlap at every possible time cannot both hold.

Example:

```ddl
o1 <fact> Window.channel.Visible() AT [0, 0] [50, 50] [50, 50];
o2 <fact> Window.channel.NotVisible() AT [40, 40] [100, 100] [60, 60];
```

Fix: make the windows follow one another (`o2` starting at 50)."#,
    ),
    error(
        "E0415",
        "a gap between observations of an external timeline that no path of transitions can fill",
        r#"The planner never adds tokens to an external timeline, but a gap before or between
its observations must still be filled by values the timeline's transitions allow, within
their minimal and maximal durations. When no path fits the gap, no plan exists. (Parameters
are not considered.)

Example:

```ddl
VALUE Visible() [10, 100] MEETS { NotVisible(); }
VALUE NotVisible() [10, 100] MEETS { Visible(); }
...
o1 <fact> Window.channel.Visible() AT [0, 0] [50, 50] [50, 50];
o2 <fact> Window.channel.Visible() AT [52, 52] [100, 100] [48, 48];   // a gap of 2
```

Fix: observe the timeline without gaps, or make the gaps long enough for the transitions
between the observed values."#,
    ),
    warning(
        "W0401",
        "a value cannot be reached on a timeline from the timeline's facts",
        r#"No path of transitions leads from a timeline's facts to one of its type's values, so
no token of that value can appear on that timeline. Harmless unless a rule needs one; it
often means a missing `MEETS` successor.

Example: a `Broken()` value that no `MEETS` block names, on a timeline whose fact is `Idle()`.

Fix: add the transition to the value, or delete the value if it is unused."#,
    ),
    warning(
        "W0402",
        "a value has no predecessor: it can only start a timeline",
        r#"Reported when a domain is checked without a problem: no `MEETS` block names the
value as a successor, so a token of it can only be the first of its timeline (a fact). With a
problem, reachability from the facts (W0401, E0402) says more.

Example:

```ddl
VALUE Idle() [1, +INF] MEETS { Busy(); }
VALUE Busy() [1, 10] MEETS { Idle(); }
VALUE Off() [1, +INF] MEETS { Idle(); }   // no value leads to Off
```

Fix: add the value as a successor where it may follow, if it is meant to be reached."#,
    ),
    warning(
        "W0403",
        "a value has no successor: a token of it can only be the last of its timeline",
        r#"The value's `MEETS` block names no successor, so once a timeline takes this value it
keeps it until the horizon.

Example:

```ddl
VALUE Done() [1, +INF]
```

Fix: add the successors it may have (`MEETS { Idle(); }`); a final state is fine as it is."#,
    ),
    warning(
        "W0404",
        "a value's minimum duration exceeds the horizon",
        r#"A token of the value lasts longer than the whole time line, so it can never be
planned.

Example:

```ddl
TEMPORAL_MODULE temporal_module = [0, 100], 100;
...
VALUE Charging() [200, 300]
```

Fix: lower the minimum duration, or extend the horizon."#,
    ),
    warning(
        "W0405",
        "an uncontrollable value without upper duration bound",
        r#"Nature decides when an uncontrollable value ends; with no upper bound it might never
end, and no plan that waits for it is dynamically controllable.

Example:

```ddl
VALUE <u> GoingTo(?x, ?y) [10, +INF]
```

Fix: give the activity its maximal duration (`[10, 20]`), or make it controllable."#,
    ),
    warning(
        "W0407",
        "a synchronization target that no relation constrains",
        r#"A rule's target is related neither to the trigger nor to another target, so it may
lie anywhere on the time line: usually a forgotten relation.

Example:

```ddl
VALUE _TakePicture() {
    cd0 <?> Window.channel.Visible();
}
```

Fix: relate it (`DURING [0, +INF] [0, +INF] cd0;`)."#,
    ),
    retired(error(
        "E0408",
        "a synchronization rule's relations contradict each other (now W0408)",
        r#"Retired: a contradictory synchronization rule was an error until issue 14; it is
warning W0408 now, as PLATINUm loads such domains. See W0408."#,
    )),
    warning(
        "W0408",
        "a synchronization rule's relations contradict each other or its tokens' durations",
        r#"The relations of a rule contradict each other or the duration bounds of its tokens,
so the planner can never apply it: only a token that needs the rule has no plan. The domain
loads, as PLATINUm's does, and every other problem of it plans. The message names the
relations and durations of the contradiction.

Example:

```ddl
VALUE _TakePicture() {
    cd0 <?> Window.channel.Visible();
    BEFORE [0, 5] cd0;
    AFTER [10, 20] cd0;
}
```

Fix: relax one of the relations named, or split the rule into alternatives (two `VALUE`
blocks for the same trigger)."#,
    ),
    warning(
        "W0410",
        "a cycle of zero-duration values",
        r#"Values whose duration is zero (`[0, 0]`) succeed each other in a cycle, so a timeline
may loop in it without time passing. The cycle has a way out (else it is E0410), but a plan
may hold any number of its tokens at one instant.

Example:

```ddl
VALUE A() [0, 0] MEETS { B(); Idle(); }
VALUE B() [0, 0] MEETS { A(); }
```

Fix: give one value of the cycle a positive maximum duration, or break the cycle."#,
    ),
    warning(
        "W0412",
        "a goal's start or end window lies outside `[origin, horizon]`",
        r#"A goal whose window has no point on the time line cannot be reached by any plan;
the problem loads (the planner will report no plan). (A fact there is E0412.)

Example:

```ddl
TEMPORAL_MODULE temporal_module = [0, 100], 100;
...
g0 <goal> Machine.m.Busy() AT [150, +INF] [1, +INF] [1, +INF];
```

Fix: move the window into `[origin, horizon]`, or extend the horizon."#,
    ),
    retired(warning(
        "W0414",
        "resources are not planned",
        r#"Retired: it said keen did not plan resources. Resources are planned now (docs/ddl3.md,
"Resources"), so the warning is no longer emitted."#,
    )),
    warning(
        "W0415",
        "an observation that nothing can follow ends before the horizon",
        r#"The last observation of an external timeline has a value without successor yet ends
before the horizon: the timeline cannot go on after it. Nothing is stated after the last
observation, so the plan cannot rely on that time anyway; the problem loads.

Example:

```ddl
VALUE Visible() [10, 100]   // no MEETS successor
...
o1 <fact> Window.channel.Visible() AT [0, 0] [50, 50] [50, 50];   // horizon 100
```

Fix: observe the timeline up to the horizon, or give the value its successors."#,
    ),
];

#[cfg(test)]
mod tests {
    use super::*;

    /// The sources whose codes must all be explained: every diagnostic of the front end is
    /// made in one of them.
    const SOURCES: [(&str, &str); 4] = [
        ("lexer.rs", include_str!("lexer.rs")),
        ("parser.rs", include_str!("parser.rs")),
        ("lower.rs", include_str!("lower.rs")),
        ("validate.rs", include_str!("validate.rs")),
    ];

    /// Every `E0123` / `W0123` written in `text`, as a quoted literal or a table row.
    fn codes_in(text: &str) -> Vec<&str> {
        let b = text.as_bytes();
        (0..b.len().saturating_sub(5))
            .filter(|&i| {
                (b[i] == b'E' || b[i] == b'W')
                    && b[i + 1..i + 5].iter().all(u8::is_ascii_digit)
                    && (i == 0 || !b[i - 1].is_ascii_alphanumeric())
                    && b.get(i + 5).is_none_or(|c| !c.is_ascii_alphanumeric())
            })
            .map(|i| &text[i..i + 5])
            .collect()
    }

    #[test]
    fn every_code_of_the_front_end_is_explained() {
        for (file, text) in SOURCES {
            for code in codes_in(text) {
                assert!(find(code).is_some(), "{code} of {file} has no explanation");
            }
        }
    }

    #[test]
    fn every_explanation_is_of_a_code_the_front_end_knows() {
        let all: Vec<&str> = SOURCES.iter().flat_map(|(_, t)| codes_in(t)).collect();
        for c in CODES {
            assert!(
                all.contains(&c.code),
                "{} is explained but never named",
                c.code
            );
        }
    }

    #[test]
    fn codes_are_unique_and_shaped_as_their_severity() {
        for (i, c) in CODES.iter().enumerate() {
            assert!(
                CODES[..i].iter().all(|d| d.code != c.code),
                "{} twice",
                c.code
            );
            let letter = if c.severity == Severity::Warning {
                'W'
            } else {
                'E'
            };
            assert!(c.code.starts_with(letter), "{}", c.code);
        }
    }

    #[test]
    fn every_live_explanation_has_an_example_and_a_fix() {
        for c in CODES.iter().filter(|c| !c.retired) {
            assert!(c.explanation.contains("Example"), "{}: no example", c.code);
            assert!(c.explanation.contains("\nFix: "), "{}: no fix", c.code);
        }
    }

    #[test]
    fn lookup_is_case_insensitive_and_suggests_near_codes() {
        assert_eq!(find("e0209").map(|c| c.code), Some("E0209"));
        assert_eq!(find("E9999"), None);
        assert_eq!(suggest("E209"), Some("E0209"));
        assert_eq!(suggest("E0299"), Some("E0229"));
        assert_eq!(suggest("E0123456"), None);
        assert_eq!(suggest("W0416"), Some("W0415"));
    }
}
