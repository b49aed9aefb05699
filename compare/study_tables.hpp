#pragma once
/// \file study_tables.hpp
/// A convergence study as the terminal shows it, as converge.json, and as tables to
/// paste into a paper (markdown and LaTeX): per back-end and quantity the levels, their
/// values or successive differences, the errors against the reference with pairwise
/// orders, the observed order, the extrapolated value with its band, the diagnostics;
/// then the pair's verdicts.
///
/// The order a study reports for a quantity (`reported_order`, a gate's `order`): the
/// least-squares slope of its error against h where the reference gives errors (finest,
/// exact, file; extrapolated scalars), else the finest triplet's observed order from
/// successive differences (extrapolated profiles).
#include <nlohmann/json.hpp>
#include <string>

#include "convergence_study.hpp"

namespace fsiv {

double reported_order(const QuantityStudy& q);

std::string study_text(const StudySpec& spec, const StudyResult& result);
/// converge.json. Besides "quantities" and "verdicts", "ladders" keeps the first
/// quantity's errors and orders per back-end, as report.py plots them.
nlohmann::json study_json(const StudySpec& spec, const StudyResult& result);
std::string study_markdown(const StudySpec& spec, const StudyResult& result);
std::string study_latex(const StudySpec& spec, const StudyResult& result);

}  // namespace fsiv
