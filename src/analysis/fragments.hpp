// Fragments: the clusters of particles still held together by intact bonds, found as the connected
// components of the bond graph (union-find). A chip is a fragment that has separated from the intact rock.
#pragma once

#include <vector>

#include "model/contact_list.hpp"

namespace rockdem {

struct Fragments {
    std::vector<Index> fragment_of;  ///< per particle: fragment id, 0 = the largest, ids by decreasing size
    std::vector<Index> size;         ///< particles per fragment, in id order (non-increasing)
    Index count() const { return Index(size.size()); }
};

/// Connected components of the intact bonds among `particle_count` particles. Ties in size are ordered by
/// the smallest particle index of each fragment, so the numbering is deterministic.
template <int D>
Fragments find_fragments(Index particle_count, const ContactList<D>& contacts);

}  // namespace rockdem
