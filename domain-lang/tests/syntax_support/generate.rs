//! Generated DDL.3 domains of any size, shared by the parse and lower benches and the
//! throughput probes.
// Each bench and test that includes this file uses only some of the generators.
#![allow(dead_code)]

use std::fmt::Write as _;

/// A syntactically valid domain of about `target` bytes exercising every construct:
/// numeric and enumeration types, state variables with parameters and MEETS constraints,
/// resources, components, and synchronizations with targets, relations and constraints.
pub fn generated_domain(target: usize) -> String {
    let mut s = String::with_capacity(target + 4096);
    s.push_str("DOMAIN Generated {\n\tTEMPORAL_MODULE tm = [0, 100000], 1000;\n");
    s.push_str("\tPAR_TYPE NumericParameterType coord = [-1000, +1000];\n");
    s.push_str("\tPAR_TYPE EnumerationParameterType loc = { l0, l1, l2, l3 };\n");
    s.push_str("\tCOMP_TYPE RenewableResource Energy (10)\n");
    let mut i = 0;
    while s.len() < target {
        let _ = write!(
            s,
            "\tCOMP_TYPE SingletonStateVariable T{i} (Idle(), _Go{i}(coord, loc), At{i}(coord, loc)) {{\n\
             \t\tVALUE Idle() [1, +INF] MEETS {{ _Go{i}(?x, ?l); }}\n\
             \t\tVALUE <u> _Go{i}(?x, ?l) [10, 30] MEETS {{ At{i}(?y, ?m); ?y = 2 * ?x + 3; ?m != ?l; }}\n\
             \t\tVALUE At{i}(?x, ?l) [1, +INF] MEETS {{ Idle(); }}\n\
             \t}}\n\
             \tCOMPONENT C{i} {{FLEXIBLE tl{i}(functional)}} : T{i};\n\
             \t// component {i} moves only with energy and while its neighbour is idle\n\
             \tSYNCHRONIZE C{i}.tl{i} {{\n\
             \t\tVALUE _Go{i}(?x, ?l) {{\n\
             \t\t\tcd0 <?> C{i}.tl{i}.Idle();\n\
             \t\t\tcd1 <!> C{i}.tl{i}.At{i}(?y, ?m);\n\
             \t\t\tr0 Energy.profile.REQUIREMENT(?amount);\n\
             \t\t\tDURING [0, +INF] [0, +INF] cd0;\n\
             \t\t\tcd0 BEFORE [0, +INF] cd1;\n\
             \t\t\tEQUALS r0;\n\
             \t\t\t?y = ?x; ?m = l2; ?amount = 3;\n\
             \t\t}}\n\
             \t}}\n"
        );
        i += 1;
    }
    s.push_str("}\n");
    s
}

/// A semantically valid domain (it lowers without error) of `types` state-variable types with `values` values each (two
/// parameters, two successors with linear and enumeration constraints per value), one
/// component per type and one synchronization per component.
pub fn generated_valid_domain(types: usize, values: usize) -> String {
    let mut s = String::from(
        "DOMAIN Generated {\n\tTEMPORAL_MODULE tm = [0, 100000], 100000;\n\
         \tPAR_TYPE NumericParameterType n = [-1000000, 1000000];\n\
         \tPAR_TYPE EnumerationParameterType e = { alpha, beta, gamma, delta };\n",
    );
    for t in 0..types {
        let sigs: Vec<String> = (0..values).map(|i| format!("V{i}(n, e)")).collect();
        let _ = writeln!(
            s,
            "\tCOMP_TYPE SingletonStateVariable Type{t} ({}) {{",
            sigs.join(", ")
        );
        for i in 0..values {
            let (a, b) = ((i + 1) % values, (i + 2) % values);
            let _ = writeln!(
                s,
                "\t\tVALUE V{i}(?x, ?s) [1, {}] MEETS {{ V{a}(?y, ?r); V{b}(?z, ?q); ?y = 2 * ?x + 3; ?r != ?s; ?z <= ?x - 1; }}",
                10 + i
            );
        }
        s.push_str("\t}\n");
    }
    for t in 0..types {
        let _ = writeln!(
            s,
            "\tCOMPONENT C{t} {{ FLEXIBLE tl(primitive) }} : Type{t};"
        );
    }
    for t in 0..types {
        let u = (t + 1) % types;
        let _ = writeln!(
            s,
            "\tSYNCHRONIZE C{t}.tl {{\n\t\tVALUE V0(?x, ?s) {{\n\t\t\tcd0 C{u}.tl.V1(?y, ?r);\n\t\t\tcd1 <!> C{u}.tl.V2(?w, ?s);\n\
             \t\t\tDURING [0, +INF] [0, +INF] cd0;\n\t\t\tcd0 BEFORE [0, 50] cd1;\n\t\t\t?y = ?x + 1;\n\t\t}}\n\t}}"
        );
    }
    s.push_str("}\n");
    s
}
