// Fusion adaptation of the AST, kept apart so that only the grammar sees it.
#pragma once

#include "compiler/parser/ast.hpp"

#include <boost/fusion/include/adapt_struct.hpp>

BOOST_FUSION_ADAPT_STRUCT(dyson::compiler::ast::Identifier, name)
BOOST_FUSION_ADAPT_STRUCT(dyson::compiler::ast::Path, parts)
BOOST_FUSION_ADAPT_STRUCT(dyson::compiler::ast::Number, value, unit)
BOOST_FUSION_ADAPT_STRUCT(dyson::compiler::ast::Boolean, value)
BOOST_FUSION_ADAPT_STRUCT(dyson::compiler::ast::StringLiteral, text)
BOOST_FUSION_ADAPT_STRUCT(dyson::compiler::ast::Operation, op, operand)
BOOST_FUSION_ADAPT_STRUCT(dyson::compiler::ast::Expression, first, rest)
BOOST_FUSION_ADAPT_STRUCT(dyson::compiler::ast::Unary, op, operand)
BOOST_FUSION_ADAPT_STRUCT(dyson::compiler::ast::Conditional, condition, if_true, if_false)
BOOST_FUSION_ADAPT_STRUCT(dyson::compiler::ast::VectorLiteral, items)
BOOST_FUSION_ADAPT_STRUCT(dyson::compiler::ast::Argument, name, value)
BOOST_FUSION_ADAPT_STRUCT(dyson::compiler::ast::Call, function, arguments)
BOOST_FUSION_ADAPT_STRUCT(dyson::compiler::ast::TypeName, name)
BOOST_FUSION_ADAPT_STRUCT(dyson::compiler::ast::Parameter, name, type, default_value)
BOOST_FUSION_ADAPT_STRUCT(dyson::compiler::ast::Declaration, kind, name, type, value)
BOOST_FUSION_ADAPT_STRUCT(dyson::compiler::ast::Equation, target, value)
BOOST_FUSION_ADAPT_STRUCT(dyson::compiler::ast::Instance, name, module, first, second)
BOOST_FUSION_ADAPT_STRUCT(dyson::compiler::ast::PlantSetting, target, value)
BOOST_FUSION_ADAPT_STRUCT(dyson::compiler::ast::PlantOption, name, value)
BOOST_FUSION_ADAPT_STRUCT(dyson::compiler::ast::Plant, name, loader, path, options, settings)
BOOST_FUSION_ADAPT_STRUCT(dyson::compiler::ast::Transition, target, kind, condition)
BOOST_FUSION_ADAPT_STRUCT(dyson::compiler::ast::EntryAction, kind, assignments)
BOOST_FUSION_ADAPT_STRUCT(dyson::compiler::ast::MachineState, name, items)
BOOST_FUSION_ADAPT_STRUCT(dyson::compiler::ast::Machine, name, initial, members, states)
BOOST_FUSION_ADAPT_STRUCT(dyson::compiler::ast::FoxInput, value, min, max, resolution)
BOOST_FUSION_ADAPT_STRUCT(dyson::compiler::ast::FoxInputs, kind, inputs)
BOOST_FUSION_ADAPT_STRUCT(dyson::compiler::ast::FoxClause, kind, value)
BOOST_FUSION_ADAPT_STRUCT(dyson::compiler::ast::Fox, name, settings, items)
BOOST_FUSION_ADAPT_STRUCT(dyson::compiler::ast::Module, kind, name, parameters, rate, body)
BOOST_FUSION_ADAPT_STRUCT(dyson::compiler::ast::Import, path)
BOOST_FUSION_ADAPT_STRUCT(dyson::compiler::ast::Constant, name, type, value)
BOOST_FUSION_ADAPT_STRUCT(dyson::compiler::ast::File, items)
