"""From PDDL text to :mod:`sgkit.pddl.model` values, with errors that point at the line.

The parser is a direct reading of the PDDL grammar (thesis 2.1.2): one small function per
construct (typed lists, formulas, effects, actions, the domain and problem sections). While
it reads, it checks what a planner would otherwise trip over much later: unknown predicates,
types, variables and objects, wrong arities and duplicate names. Each check raises a
:class:`~sgkit.errors.PDDLError` naming file, line and column.

Argument *types* are not checked here but by :mod:`sgkit.pddl.typecheck`, once domain and
problem are both known; every atom keeps its place in the file (``Atom.at``) for that check.

Two leniencies match Fast Downward's, because real files rely on them:

* a predicate or function *declaration* may repeat a parameter name (IPC logistics00
  declares ``(in ?obj ?obj)``): names there only count arguments, so it is a warning; the
  parameters of actions and quantifiers, which bind names, must be distinct;
* a name in an action body that is not a declared constant (``alfred.pddl``'s
  ``SinkBasinType``) is accepted in the domain and must be declared by each problem; see
  :func:`undeclared_constants`.

Undeclared requirements (``or`` without ``:disjunctive-preconditions``, say) are collected
as warnings in :attr:`Parser.warnings`, since many published files omit them; pass
``strict=True`` to make them errors.
"""

from __future__ import annotations

from pathlib import Path

from ..errors import PDDLError, UnsupportedFeature
from .lexer import SList, Symbol, read_sexpr
from .model import (ROOT_TYPE, TRUE, Action, And, AndEffect, Atom, DerivedRule, Domain,
                    Effect, Exists,
                    Forall, ForallEffect, Formula, Function, Imply, Increase, Literal, Not,
                    Or, Predicate, Problem, TypedName, When, is_variable)
from .walk import walk

SUPPORTED_REQUIREMENTS = {
    ":strips", ":typing", ":negative-preconditions", ":disjunctive-preconditions",
    ":equality", ":existential-preconditions", ":universal-preconditions",
    ":quantified-preconditions", ":conditional-effects", ":adl", ":action-costs",
    ":derived-predicates",
}
_IMPLIED = {
    ":adl": {":strips", ":typing", ":negative-preconditions", ":disjunctive-preconditions",
             ":equality", ":quantified-preconditions", ":existential-preconditions",
             ":universal-preconditions", ":conditional-effects"},
    ":quantified-preconditions": {":existential-preconditions", ":universal-preconditions"},
}
_NUMERIC_COMPARISONS = {">", "<", ">=", "<="}
_NUMERIC_EFFECTS = {"increase", "decrease", "assign", "scale-up", "scale-down"}
_OTHER_EFFECTS = {"probabilistic", "oneof"}
_TOTAL_COST = "total-cost"


def parse_domain(text: str, file: str | None = None, strict: bool = False) -> Domain:
    return Parser(file, strict).domain(read_sexpr(text, file))


def parse_problem(text: str, domain: Domain, file: str | None = None,
                  strict: bool = False) -> Problem:
    return Parser(file, strict).problem(read_sexpr(text, file), domain)


def read_text(path: str | Path) -> str:
    """A file's text, or a PDDLError (not an OSError or UnicodeError) naming it."""
    try:
        return Path(path).read_text(encoding="utf-8")
    except UnicodeDecodeError as error:
        line, column = _byte_position(error.object, error.start)
        raise PDDLError(f"not a text file (byte {error.start} is not UTF-8)", str(path),
                        line, column) from None
    except OSError as error:
        raise PDDLError(f"cannot read file: {error.strerror}", str(path)) from None


def _byte_position(data: bytes, offset: int) -> tuple[int, int]:
    """The line and column (counted in characters) of byte ``offset``."""
    before = data[:offset]
    line_start = before.rfind(b"\n") + 1
    column = len(before[line_start:].decode("utf-8", errors="replace")) + 1
    return before.count(b"\n") + 1, column


def load_domain(path: str | Path, strict: bool = False) -> Domain:
    return parse_domain(read_text(path), str(path), strict)


def load_problem(path: str | Path, domain: Domain, strict: bool = False) -> Problem:
    return parse_problem(read_text(path), domain, str(path), strict)


class _Scope:
    """What names mean inside one action, goal or quantifier: variables and objects."""

    def __init__(self, variables: dict[str, TypedName], objects: set[str] | None) -> None:
        self.variables = variables
        self.objects = objects          # None: in a domain, where problems add objects

    def extended(self, new: tuple[TypedName, ...]) -> "_Scope":
        return _Scope({**self.variables, **{v.name: v for v in new}}, self.objects)


class Parser:
    """One parse of one file; holds the file name for error messages."""

    def __init__(self, file: str | None = None, strict: bool = False) -> None:
        self.file = file
        self.strict = strict
        self.warnings: list[str] = []
        self.requirements: set[str] = set()
        self.types: set[str] = {ROOT_TYPE}
        self.predicates: dict[str, Predicate] = {}
        self.functions: dict[str, Function] = {}
        self.constants: set[str] = set()

    # --- errors and small readers --------------------------------------------------------

    def where(self, node: Symbol | SList) -> tuple[str | None, int, int]:
        """The (file, line, column) an atom keeps for later checks (``Atom.at``)."""
        return (self.file, *node.lines.position(node.offset))

    def error(self, message: str, at: Symbol | SList | None = None) -> PDDLError:
        return PDDLError(message, self.file, getattr(at, "line", None), getattr(at, "column", None))

    def unsupported(self, construct: str, at: Symbol | SList) -> UnsupportedFeature:
        return UnsupportedFeature(f"'{construct}' is not supported by sgkit (numeric fluents "
                                  "beyond action costs, durative actions and "
                                  "non-deterministic effects are not implemented)", self.file, at.line, at.column)

    def symbol(self, node: Symbol | SList, what: str) -> Symbol:
        if not isinstance(node, Symbol):
            raise self.error(f"expected {what} but found a list", node)
        return node

    def plain_name(self, node: Symbol | SList, what: str) -> Symbol:
        """A symbol that names something (a domain, a problem, an action): not a ``?x``,
        which PDDL reserves for variables."""
        name = self.symbol(node, what)
        if is_variable(name):
            raise self.error(f"expected {what} but found the variable '{name}'", name)
        return name

    def slist(self, node: Symbol | SList, what: str) -> SList:
        if not isinstance(node, SList):
            raise self.error(f"expected {what} in parentheses but found '{node}'", node)
        return node

    def head(self, node: SList, what: str) -> Symbol:
        if not node:
            raise self.error(f"expected {what} but found '()'", node)
        return self.symbol(node[0], what)

    def need(self, requirement: str, at: Symbol | SList) -> None:
        """Note that a construct needs a requirement the file may not have declared."""
        if self.requirements & ({requirement} | {r for r, implied in _IMPLIED.items()
                                                if requirement in implied}):
            return
        message = f"uses {requirement} but does not declare it in :requirements"
        if self.strict:
            raise self.error(message, at)
        self.warn(message, at)

    def warn(self, message: str, at: Symbol | SList) -> None:
        self.warnings.append(f"{self.file or '<string>'}:{at.line}:{at.column}: warning: {message}")

    # --- typed lists -----------------------------------------------------------------

    def typed_list(self, items: list, what: str, allow_variables: bool,
                   distinct: bool = True) -> tuple[TypedName, ...]:
        """``a b - t c - (either t1 t2) d`` as TypedNames; untyped names are objects.

        A repeated name is an error, or only a warning when not ``distinct`` (declarations).
        """
        result: list[TypedName] = []
        pending: list[Symbol] = []
        index = 0
        while index < len(items):
            item = items[index]
            if isinstance(item, Symbol) and item == "-":
                if index + 1 >= len(items):
                    raise self.error(f"expected a type after '-' in the {what}", item)
                if not pending:
                    raise self.error(f"'-' with no names before it in the {what}", item)
                types = self.type_reference(items[index + 1])
                result += [TypedName(str(name), types) for name in pending]
                pending = []
                index += 2
                continue
            name = self.symbol(item, f"a name in the {what}")
            if is_variable(name) != allow_variables:
                kind = "a variable (?x)" if allow_variables else "a name (not a ?variable)"
                raise self.error(f"expected {kind} in the {what} but found '{name}'", name)
            pending.append(name)
            index += 1
        result += [TypedName(str(name)) for name in pending]
        self.no_duplicates([r.name for r in result], items, what, warn=not distinct)
        return tuple(result)

    def type_reference(self, node: Symbol | SList) -> tuple[str, ...]:
        if isinstance(node, SList):
            if self.head(node, "'either'") != "either" or len(node) < 2:
                raise self.error("expected a type name or (either type ...)", node)
            self.need(":typing", node)
            names = tuple(str(self.symbol(t, "a type name")) for t in node[1:])
            at = node
        else:
            names, at = (str(node),), node
        for name in names:
            if name not in self.types:
                raise self.error(f"unknown type '{name}'", at)
        return names

    def no_duplicates(self, names: list[str], nodes: list, what: str, warn: bool = False) -> None:
        seen: set[str] = set()
        for name in names:
            if name in seen:        # point at the second occurrence, the repetition
                same = [n for n in nodes if isinstance(n, Symbol) and n == name]
                at = same[1] if len(same) > 1 else next(iter(same), None)
                if not warn:
                    raise self.error(f"duplicate name '{name}' in the {what}", at)
                self.warn(f"repeated name '{name}' in the {what} (a declaration only counts "
                          "its arguments)", at)
            seen.add(name)

    # --- formulas --------------------------------------------------------------------

    def term(self, node: Symbol | SList, scope: _Scope) -> str:
        name = self.symbol(node, "a variable or object name")
        if is_variable(name):
            if name not in scope.variables:
                raise self.error(f"unknown variable '{name}'", name)
        elif scope.objects is not None and name not in scope.objects:
            raise self.error(f"unknown object '{name}'", name)
        return str(name)

    def atom(self, node: SList, scope: _Scope) -> Atom:
        name = self.head(node, "a predicate name")
        args = tuple(self.term(arg, scope) for arg in node[1:])
        if name == "=":
            self.need(":equality", node)
            if len(args) != 2:
                raise self.error(f"'=' takes 2 arguments, got {len(args)}", node)
            return Atom("=", args, at=self.where(node))
        predicate = self.predicates.get(name)
        if predicate is None:
            raise self.error(f"unknown predicate '{name}'", name)
        if predicate.arity != len(args):
            raise self.error(f"wrong arity: '{name}' takes {predicate.arity} argument(s), "
                             f"got {len(args)}", name)
        return Atom(str(name), args, at=self.where(node))

    def formula(self, node: Symbol | SList, scope: _Scope) -> Formula:
        node = self.slist(node, "a formula")
        if not node:
            return TRUE
        head = self.head(node, "a formula")
        if head in ("and", "or"):
            parts = tuple(self.formula(part, scope) for part in node[1:])
            if head == "or":
                self.need(":disjunctive-preconditions", node)
                return Or(parts)
            return And(parts)
        if head == "not":
            self.arity_of(node, 1)
            inner = self.formula(node[1], scope)
            if not (isinstance(inner, Atom) and inner.predicate == "="):
                self.need(":negative-preconditions", node)
            return Not(inner)
        if head == "imply":
            self.arity_of(node, 2)
            self.need(":disjunctive-preconditions", node)
            return Imply(self.formula(node[1], scope), self.formula(node[2], scope))
        if head in ("exists", "forall"):
            self.arity_of(node, 2)
            self.need(":existential-preconditions" if head == "exists"
                      else ":universal-preconditions", node)
            variables = self.typed_list(self.slist(node[1], "quantified variables"),
                                        f"variables of '{head}'", allow_variables=True)
            body = self.formula(node[2], scope.extended(variables))
            return Exists(variables, body) if head == "exists" else Forall(variables, body)
        if head in _NUMERIC_COMPARISONS:
            raise self.unsupported(f"numeric comparison ({head} ...)", node)
        return self.atom(node, scope)

    def arity_of(self, node: SList, count: int) -> None:
        if len(node) != count + 1:
            raise self.error(f"'{node[0]}' takes {count} argument(s), got {len(node) - 1}", node)

    # --- effects ---------------------------------------------------------------------

    def effect(self, node: Symbol | SList, scope: _Scope) -> Effect:
        node = self.slist(node, "an effect")
        if not node:
            return AndEffect(())
        head = self.head(node, "an effect")
        if head == "and":
            return AndEffect(tuple(self.effect(part, scope) for part in node[1:]))
        if head == "not":
            self.arity_of(node, 1)
            return Literal(self.atom(self.slist(node[1], "an atom"), scope), negated=True)
        if head == "forall":
            self.arity_of(node, 2)
            self.need(":conditional-effects", node)
            variables = self.typed_list(self.slist(node[1], "quantified variables"),
                                        "variables of 'forall'", allow_variables=True)
            return ForallEffect(variables, self.effect(node[2], scope.extended(variables)))
        if head == "when":
            self.arity_of(node, 2)
            self.need(":conditional-effects", node)
            return When(self.formula(node[1], scope), self.effect(node[2], scope))
        if head in _NUMERIC_EFFECTS:
            return self.cost_effect(node, scope)
        if head in _OTHER_EFFECTS:
            raise self.unsupported(f"non-deterministic effect ({head} ...)", node)
        atom = self.atom(node, scope)
        if atom.predicate == "=":
            raise self.error("'=' cannot be an effect", node)
        return Literal(atom)

    def cost_effect(self, node: SList, scope: _Scope) -> Increase:
        head = node[0]
        target = node[1] if len(node) == 3 else None
        if (head != "increase" or not isinstance(target, SList) or len(target) != 1
                or target[0] != _TOTAL_COST):
            raise self.unsupported(f"numeric effect ({head} ...) other than "
                                   "(increase (total-cost) ...)", node)
        self.need(":action-costs", node)
        amount = node[2]
        if isinstance(amount, Symbol):
            try:
                return Increase(float(amount))
            except ValueError:
                raise self.error(f"expected a number or a function term, found '{amount}'",
                                 amount) from None
        return Increase(self.function_term(amount, scope))

    def function_term(self, node: SList, scope: _Scope) -> Atom:
        """``(f t1 ... tn)``: a declared function applied to as many terms as it takes."""
        name = self.head(node, "a function name")
        function = self.functions.get(name)
        if function is None:
            raise self.error(f"unknown function '{name}'", name)
        args = tuple(self.term(arg, scope) for arg in node[1:])
        if len(args) != len(function.parameters):
            raise self.error(f"wrong arity: '{name}' takes {len(function.parameters)} "
                             f"argument(s), got {len(args)}", name)
        return Atom(str(name), args, at=self.where(node))

    # --- the domain ------------------------------------------------------------------

    def definition(self, node: SList, kind: str) -> tuple[str, list]:
        """Check ``(define (kind name) ...)`` and return the name and the sections."""
        if self.head(node, "'define'") != "define" or len(node) < 2:
            raise self.error("expected '(define ...)'", node)
        header = self.slist(node[1], f"'({kind} name)'")
        if len(header) != 2 or self.head(header, kind) != kind:
            found = header[0] if header and isinstance(header[0], Symbol) else "?"
            raise self.error(f"expected '({kind} name)' but found '({found} ...)'", header)
        sections = [self.slist(section, "a section such as (:init ...)") for section in node[2:]]
        for section in sections:
            self.head(section, "a section keyword")
        return str(self.plain_name(header[1], f"the {kind} name")), sections

    def requirements_section(self, section: SList) -> tuple[str, ...]:
        names = []
        for item in section[1:]:
            name = self.symbol(item, "a requirement")
            if name not in SUPPORTED_REQUIREMENTS:
                raise UnsupportedFeature(f"requirement '{name}' is not supported by sgkit",
                                         self.file, name.line, name.column)
            names.append(str(name))
        self.requirements |= set(names)
        return tuple(names)

    def domain(self, node: SList) -> Domain:
        name, sections = self.definition(node, "domain")
        parts: dict[str, object] = {"requirements": (), "types": (), "constants": (),
                                    "predicates": (), "functions": ()}
        actions: list[Action] = []
        derived: list[DerivedRule] = []
        for section in sections:
            keyword = section[0]
            if keyword == ":requirements":
                parts["requirements"] = self.requirements_section(section)
            elif keyword == ":types":
                self.need(":typing", section)
                parts["types"] = self.types_section(section)
            elif keyword in (":constants", ":predicates", ":functions") and parts[keyword[1:]]:
                raise self.error(f"a second {keyword} section", section)
            elif keyword == ":constants":
                parts["constants"] = self.typed_list(section[1:], "constants", allow_variables=False)
                self.constants = {c.name for c in parts["constants"]}
            elif keyword == ":predicates":
                parts["predicates"] = self.predicates_section(section)
            elif keyword == ":functions":
                parts["functions"] = self.functions_section(section)
            elif keyword == ":action":
                actions.append(self.action(section))
            elif keyword == ":derived":
                derived.append(self.derived_rule(section))
            elif keyword in (":durative-action", ":process", ":event"):
                raise self.unsupported(str(keyword), keyword)
            else:
                raise self.error(f"unknown domain section '{keyword}'", keyword)
        self.no_duplicates([a.name for a in actions], [s[1] for s in sections if len(s) > 1],
                           "actions")
        self.no_derived_effects(actions, {rule.name for rule in derived}, sections)
        return Domain(name, actions=tuple(actions), derived=tuple(derived), **parts)

    def derived_rule(self, section: SList) -> DerivedRule:
        """``(:derived (name ?x - t ...) formula)``; the predicate must be declared."""
        if len(section) != 3:
            raise self.error("expected '(:derived (predicate ?x ...) formula)'", section)
        self.need(":derived-predicates", section)
        head = self.slist(section[1], "the derived predicate and its parameters")
        name = self.head(head, "a predicate name")
        predicate = self.predicates.get(name)
        if predicate is None:
            raise self.error(f"unknown predicate '{name}' (declare derived predicates in "
                             ":predicates)", name)
        parameters = self.typed_list(head[1:], f"parameters of derived '{name}'",
                                     allow_variables=True)
        if len(parameters) != predicate.arity:
            raise self.error(f"wrong arity: '{name}' takes {predicate.arity} argument(s), "
                             f"got {len(parameters)}", name)
        # An untyped head parameter takes the type the :predicates declaration gives it.
        parameters = tuple(TypedName(p.name, declared.types) if p.types == (ROOT_TYPE,) else p
                           for p, declared in zip(parameters, predicate.parameters))
        body = self.formula(section[2], _Scope({p.name: p for p in parameters}, None))
        return DerivedRule(str(name), parameters, body)

    def no_derived_effects(self, actions: list[Action], derived: set[str],
                           sections: list[SList]) -> None:
        """Actions may not change a derived predicate: its value comes from its rules."""
        for action, section in zip(actions, (s for s in sections if s[0] == ":action")):
            clash = {n.atom.predicate for n in walk(action.effect)
                     if isinstance(n, Literal)} & derived
            if clash:
                raise self.error(f"action '{action.name}' changes the derived predicate "
                                 f"'{min(clash)}'", section)

    def types_section(self, section: SList) -> tuple[TypedName, ...]:
        # Types may be used as parents before they are declared: declare all names first.
        self.types |= {str(item) for item in section[1:]
                       if isinstance(item, Symbol) and item != "-"}
        for item in section[1:]:
            if isinstance(item, SList):
                self.types |= {str(t) for t in item[1:] if isinstance(t, Symbol)}
        declared = self.typed_list(section[1:], "types", allow_variables=False)
        return tuple(t for t in declared if t.name != ROOT_TYPE)

    def predicates_section(self, section: SList) -> tuple[Predicate, ...]:
        return tuple(self.declaration(item, "predicate", self.predicates, Predicate)
                     for item in section[1:])

    def declaration(self, node: Symbol | SList, what: str, declared: dict,
                    make: type[Predicate] | type[Function]) -> Predicate | Function:
        """``(name ?p - type ...)``: a predicate or function ``make(name, parameters)``,
        entered in ``declared`` (a name declared twice is an error)."""
        item = self.slist(node, f"a {what} declaration")
        name = self.head(item, f"a {what} name")
        if name in declared:
            raise self.error(f"duplicate {what} '{name}'", name)
        declared[name] = make(str(name), self.typed_list(item[1:], f"parameters of '{name}'",
                                                         allow_variables=True, distinct=False))
        return declared[name]

    def functions_section(self, section: SList) -> tuple[Function, ...]:
        result = []
        items = section[1:]
        index = 0
        while index < len(items):
            result.append(self.declaration(items[index], "function", self.functions, Function))
            index += 1
            if index < len(items) and items[index] == "-":     # "- number" result type
                if index + 1 >= len(items) or items[index + 1] != "number":
                    raise self.unsupported("function type other than number", items[index])
                index += 2
        return tuple(result)

    def action(self, section: SList) -> Action:
        if len(section) < 2:
            raise self.error("expected an action name after ':action'", section)
        name = self.plain_name(section[1], "an action name")
        fields: dict[str, Symbol | SList] = {}
        rest = section[2:]
        if len(rest) % 2:
            raise self.error(f"action '{name}': expected ':keyword value' pairs", rest[-1])
        for key, value in zip(rest[::2], rest[1::2]):
            key = self.symbol(key, "':parameters', ':precondition' or ':effect'")
            if key not in (":parameters", ":precondition", ":effect"):
                raise self.error(f"action '{name}': unknown field '{key}'", key)
            if key in fields:
                raise self.error(f"action '{name}': '{key}' given twice", key)
            fields[key] = value
        parameters = self.typed_list(self.slist(fields.get(":parameters", SList()),
                                                "the parameter list"),
                                     f"parameters of '{name}'", allow_variables=True)
        scope = _Scope({p.name: p for p in parameters}, None)
        precondition = self.formula(fields[":precondition"], scope) \
            if ":precondition" in fields else TRUE
        effect = self.effect(fields[":effect"], scope) if ":effect" in fields else AndEffect(())
        return Action(str(name), parameters, precondition, effect)

    # --- the problem -----------------------------------------------------------------

    def problem(self, node: SList, domain: Domain) -> Problem:
        name, sections = self.definition(node, "problem")
        self.requirements = set(domain.requirements)
        self.types = set(domain.supertypes())
        self.predicates = {p.name: p for p in domain.predicates}
        self.functions = {f.name: f for f in domain.functions}
        parts: dict[str, object] = {}
        seen: set[str] = set()
        for section in sections:
            keyword = section[0]
            if keyword in seen:
                raise self.error(f"a second {keyword} section", section)
            seen.add(str(keyword))
            if keyword == ":domain":
                if len(section) != 2:
                    raise self.error("expected '(:domain name)'", section)
                domain_name = self.symbol(section[1], "the domain name")
                if domain_name != domain.name:
                    raise self.error(f"problem is for domain '{domain_name}' but the domain "
                                     f"is '{domain.name}'", domain_name)
            elif keyword == ":requirements":
                parts["requirements"] = self.requirements_section(section)
            elif keyword == ":objects":
                parts["objects"] = self.objects_section(section, domain)
            elif keyword == ":init":
                parts["init"], parts["numeric_init"] = self.init_section(section, domain, parts)
            elif keyword == ":goal":
                if len(section) != 2:
                    raise self.error("expected '(:goal formula)'", section)
                parts["goal"] = self.formula(section[1], self.object_scope(domain, parts))
            elif keyword == ":metric":
                parts["metric"] = self.metric_section(section)
            else:
                raise self.error(f"unknown problem section '{keyword}'", keyword)
        if ":domain" not in seen:
            raise self.error("missing '(:domain name)'", node)
        if "goal" not in parts:
            raise self.error("missing '(:goal ...)'", node)
        problem = Problem(name, domain.name, source=self.file, **parts)
        missing = undeclared_constants(domain) - {o.name for o in problem.objects}
        if missing:
            names = ", ".join(sorted(missing))
            at = next((s for s in sections if s[0] == ":objects"), node)
            raise self.error(f"the domain's actions name {names}, which is neither a domain "
                             "constant nor an object of this problem", at)
        return problem

    def objects_section(self, section: SList, domain: Domain) -> tuple[TypedName, ...]:
        objects = self.typed_list(section[1:], "objects", allow_variables=False)
        constants = {c.name for c in domain.constants}
        for obj in objects:
            if obj.name in constants:
                at = next(s for s in section[1:] if s == obj.name)
                raise self.error(f"object '{obj.name}' is already a domain constant", at)
        return objects

    def object_scope(self, domain: Domain, parts: dict) -> _Scope:
        names = {o.name for o in parts.get("objects", ())} | {c.name for c in domain.constants}
        return _Scope({}, names)

    def init_section(self, section: SList, domain: Domain,
                     parts: dict) -> tuple[tuple[Atom, ...], tuple[tuple[Atom, float], ...]]:
        scope = self.object_scope(domain, parts)
        atoms: list[Atom] = []
        numbers: list[tuple[Atom, float]] = []
        for item in section[1:]:
            item = self.slist(item, "an initial fact")
            head = self.head(item, "a predicate name")
            if head == "=" and len(item) == 3 and isinstance(item[1], SList):
                numbers.append(self.numeric_fact(item, scope))
            elif head == "not":
                continue        # closed world: a negative initial fact says nothing new
            else:
                atom = self.atom(item, scope)
                if atom.predicate == "=":
                    raise self.error("'=' between objects cannot be an initial fact", item)
                if atom.predicate in domain.derived_predicates:
                    raise self.error(f"'{atom.predicate}' is a derived predicate and cannot "
                                     "be an initial fact", item)
                atoms.append(atom)
        return tuple(dict.fromkeys(atoms)), tuple(numbers)

    def numeric_fact(self, item: SList, scope: _Scope) -> tuple[Atom, float]:
        term = self.function_term(item[1], scope)
        value = self.symbol(item[2], "a number")
        try:
            return term, float(value)
        except ValueError:
            raise self.error(f"expected a number but found '{value}'", value) from None

    def metric_section(self, section: SList) -> str:
        if (len(section) == 3 and section[1] == "minimize" and isinstance(section[2], SList)
                and len(section[2]) == 1 and section[2][0] == _TOTAL_COST):
            return "minimize (total-cost)"
        raise self.unsupported("metric other than (minimize (total-cost))", section)


def undeclared_constants(domain: Domain) -> set[str]:
    """Names used in the domain's actions that the domain never declares as constants.

    Fast Downward resolves such names at problem time; sgkit does the same, so each problem
    of such a domain must declare them as objects (the parser checks it).
    """
    trees = [a.precondition for a in domain.actions] + [a.effect for a in domain.actions]
    found = {arg for tree in trees + [rule.body for rule in domain.derived]
             for n in walk(tree) if isinstance(n, Atom) for arg in n.args if not is_variable(arg)}
    return found - {c.name for c in domain.constants}
