// The contact parameters of each unordered pair of materials: one row (ContactParams) per pair, which the pair loop
// and the SIMD lanes read, and for every model other than the brittle law a table of its own parameters, sized only
// when a pair uses that model.
#pragma once

#include <cstddef>
#include <tuple>
#include <utility>
#include <type_traits>
#include <vector>

#include "contact/contact_models.hpp"
#include "model/material.hpp"

namespace rockdem {

/// Contact parameters per unordered pair of materials, indexed by material index.
class InteractionTable {
public:
    void resize(int material_count) {
        n_ = material_count;
        table_.assign(std::size_t(n_) * n_, ContactParams{});
        std::apply([](auto&... t) { (t.clear(), ...); }, models_);
    }
    int material_count() const { return n_; }
    /// One material more, with no pairs; every pair defined so far keeps its parameters.
    void add_material() {
        InteractionTable old = *this;
        resize(n_ + 1);
        for (int a = 0; a < old.n_; ++a)
            for (int b = 0; b < old.n_; ++b) {
                const std::size_t from = old.index(a, b), to = index(a, b);
                table_[to] = old.table_[from];
                copy_model_row(old, from, to, std::make_index_sequence<ContactModels::count>{});
            }
    }
    /// The pair (a, b) with the parameters p of its model p.model (0, the default: the brittle law; another
    /// model's own parameters are those set for the pair by set_model).
    void set(int a, int b, ContactParams p) {
        p.defined = true;
        put(a, b, p);
    }
    /// The pair (a, b) with model M and its parameters: the row is M's linear contact (M::contact_params).
    template <typename M>
    void set_model(int a, int b, const typename M::Parameters& mp) {
        ContactParams p = M::contact_params(mp);
        p.defined = true;
        p.model = model_number<M>();
        put(a, b, p);
        if constexpr (!std::is_same_v<typename M::Parameters, ContactParams>) {
            auto& t = std::get<model_number<M>()>(models_);
            if (t.size() != table_.size()) t.assign(table_.size(), typename M::Parameters{});
            typename M::Parameters stored = mp;
            if constexpr (requires { M::prepared(mp); }) stored = M::prepared(mp);  // its derived constants
            t[index(a, b)] = stored, t[index(b, a)] = stored;
        }
    }
    const ContactParams& get(int a, int b) const { return table_[index(a, b)]; }
    int pair_index(int a, int b) const { return int(index(a, b)); }
    const ContactParams& by_pair_index(int k) const { return table_[std::size_t(k)]; }
    /// Model M's own parameters of pair index k (M must be that pair's model).
    template <typename M>
    const typename M::Parameters& parameters(int k) const {
        if constexpr (std::is_same_v<typename M::Parameters, ContactParams>)
            return table_[std::size_t(k)];
        else
            return std::get<model_number<M>()>(models_)[std::size_t(k)];
    }
    /// The first state bits of a slot of pair index k: kOtherModel unless its model is the brittle law.
    std::uint8_t slot_state(int k) const {
        return table_[std::size_t(k)].model == model_number<Brittle>() ? std::uint8_t(0) : std::uint8_t(kOtherModel);
    }
    /// f(Model{}, row, parameters) for pair index k, with its model's type and own parameters.
    template <typename F>
    void with_model(int k, F&& f) const {
        const ContactParams& row = table_[std::size_t(k)];
        with_contact_model(row.model, [&](auto model) { f(model, row, parameters<decltype(model)>(k)); });
    }
    /// Whether some defined pair uses model number m.
    bool uses_model(std::size_t m) const {
        for (const ContactParams& p : table_)
            if (p.defined && p.model == m) return true;
        return false;
    }

private:
    template <std::size_t... M>
    void copy_model_row(const InteractionTable& old, std::size_t from, std::size_t to, std::index_sequence<M...>) {
        ((std::get<M>(old.models_).empty() ? void()
                                           : (std::get<M>(models_).resize(table_.size()),
                                              void(std::get<M>(models_)[to] = std::get<M>(old.models_)[from]))),
         ...);
    }
    void put(int a, int b, const ContactParams& p) { table_[index(a, b)] = p, table_[index(b, a)] = p; }
    std::size_t index(int a, int b) const { return std::size_t(a) * n_ + b; }
    int n_ = 0;
    std::vector<ContactParams> table_;
    ContactModels::ParameterTables models_;
};

}  // namespace rockdem
