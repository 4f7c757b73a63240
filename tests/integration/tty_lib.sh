# Shared by the terminal-client tests (source after lib.sh): a tmux server of the test's own, a
# session per terminal client, and helpers to read its pane (capture-pane) and type into it
# (send-keys). Every expectation met saves the pane under $PANES (when set) for a person to read.
TMUX_SOCK="arl-tty-$$"
tmx() { tmux -L "$TMUX_SOCK" "$@"; }
trap 'tmx kill-server 2>/dev/null || true; cleanup' EXIT
PANE_STEP=0
# tty_session NAME COMMAND: runs COMMAND (a shell command line) in a new 110x60 terminal.
tty_session() { tmx new-session -d -s "$1" -x 110 -y 60 "$2"; }
# pane_of NAME: what the terminal shows, with its scrollback; wrapped lines joined (-J).
pane_of() { tmx capture-pane -p -J -t "$1" -S -400; }
# expect_in NAME PATTERN [SECONDS]: waits until the terminal shows PATTERN (a fixed string).
expect_in() {
  local deadline=$(( $(date +%s) + ${3:-30} ))
  until pane_of "$1" | grep -qF -- "$2"; do
    [ "$(date +%s)" -lt "$deadline" ] || { pane_of "$1"; fail "terminal $1 never showed '$2'"; }
    sleep 0.1
  done
  PANE_STEP=$((PANE_STEP + 1))
  [ -z "${PANES:-}" ] || pane_of "$1" > "$PANES/$(printf %02d $PANE_STEP)-$1.txt"
}
# send_to NAME LINE: types LINE and Enter.
send_to() { tmx send-keys -t "$1" -l -- "$2"; tmx send-keys -t "$1" Enter; }
count_in() { pane_of "$1" | grep -cF -- "$2" || true; }

# One terminal, session "rate": the shorthands the single-client tests use.
pane() { pane_of rate; }
expect() { expect_in rate "$@"; }
send() { send_to rate "$1"; }
count() { count_in rate "$1"; }
