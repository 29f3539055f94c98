// The registry of contact models: every model a scenario's [[interactions]] may name (model = "..."), in the order
// of their numbers (ContactParams::model). Each is declared in its own file under contact/ (what it declares:
// contact/contact_model.hpp); adding one is that file and one entry in the list below (docs/method.md,
// "Contact models").
#pragma once

#include <cstdint>
#include <string>
#include <type_traits>

#include "contact/brittle.hpp"
#include "contact/contact_model.hpp"
#include "contact/parallel_bond.hpp"

namespace rockdem {

using ContactModels = ModelList<Brittle, ParallelBond>;

/// The number of model M in the registry.
template <typename M>
constexpr std::uint8_t model_number() {
    constexpr std::uint8_t k = ContactModels::index_of<M>();
    static_assert(k != 0xff, "the model is not registered in contact/contact_models.hpp");
    return k;
}
static_assert(model_number<Brittle>() == 0, "the paper's law is model 0, the default of every pair");

/// The number of the model called `name`, or -1.
inline int find_contact_model(const std::string& name) {
    int found = -1;
    ContactModels::for_each([&](auto model, std::size_t k) {
        if (name == decltype(model)::name) found = int(k);
    });
    return found;
}
/// The name of model number k.
inline const char* contact_model_name(std::size_t k) {
    const char* found = "?";
    ContactModels::for_each([&](auto model, std::size_t n) {
        if (n == k) found = decltype(model)::name;
    });
    return found;
}
/// The name of the model whose History<D> is H (a history type with fields belongs to one model).
template <int D, typename H>
constexpr const char* model_of_history() {
    const char* found = "?";
    ContactModels::for_each([&](auto model, std::size_t) {
        if constexpr (std::is_same_v<typename decltype(model)::template History<D>, H>) found = decltype(model)::name;
    });
    return found;
}
/// f(Model{}) for model number k.
template <typename F>
void with_contact_model(std::size_t k, F&& f) {
    ContactModels::for_each([&](auto model, std::size_t n) {
        if (n == k) f(model);
    });
}

}  // namespace rockdem
