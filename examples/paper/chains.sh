# The chain count of a reverse-Poiseuille scene, sourced by rpf.sh and
# rpf-campaign.sh so that the quick runs and the campaign's long runs hold the
# same chains.
#
#   chain_count <box sites X,Y,Z> <beads per chain> <fraction of the sites in chains>
#
# prints floor(X Y Z fraction / beads), or 0 for the pure solvent (beads 0).
if [ "${BASH_SOURCE[0]}" = "$0" ]; then
    echo "chains.sh is sourced by rpf.sh and rpf-campaign.sh" >&2
    exit 2
fi
chain_count() {
    if [ "$2" -gt 0 ]; then
        awk -v b="$1" -v n="$2" -v f="$3" \
            'BEGIN { split(b, s, ","); printf "%d\n", s[1] * s[2] * s[3] * f / n }'
    else
        echo 0
    fi
}
