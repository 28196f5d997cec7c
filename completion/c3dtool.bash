# bash completion for c3dtool                                -*- shell-script -*-
#
# Commands and each command's options come from the tool itself
# (`c3dtool --help`, `c3dtool COMMAND --help`), so they follow the installed
# version; the values of a few options are listed here; everything else
# completes file names.  Installed as share/bash-completion/completions/c3dtool.

# The command names, one a line: the "Commands:" block of c3dtool --help.
_c3dtool_commands()
{
    "$1" --help 2>/dev/null | awk '/^Commands:/ { on = 1; next }
        on && /^  [a-z]/ { print $1; next } on { exit }'
}

# Every option a command's help names (-o and --long-names).
_c3dtool_options()
{
    "$1" "$2" --help 2>/dev/null | grep -oE '(^|[][ (|,])(-o|--[a-z][a-z0-9-]*)' |
        sed -E 's/^[][ (|,]//' | sort -u
    printf '%s\n' --help
}

# Words for the value of option $1 (status 1: no fixed list).
_c3dtool_values()
{
    case $1 in
        --layout) echo "wide long" ;;
        --processor) echo "intel dec mips" ;;
        --storage) echo "int integer float" ;;
        --time) echo "capture trial" ;;
        --from) echo "path memory io" ;;
        --write) echo "intel-int intel-float dec-int dec-float mips-int mips-float" ;;
        *) return 1 ;;
    esac
}

# Options whose value is no file name: complete nothing for it.
_c3dtool_takes_plain_value()
{
    case $1 in
        --frames|--points|--channels|--analog|--plate|--jobs|--repeat|--threads|\
        --seed|--rate|--samples|--scale|--offset|--gen-scale|--channel|--add|\
        --remove|--tolerance|--units|--rotate|--max-error) return 0 ;;
    esac
    return 1
}

_c3dtool()
{
    local cur prev tool command i words
    cur=${COMP_WORDS[COMP_CWORD]}
    prev=
    ((COMP_CWORD > 0)) && prev=${COMP_WORDS[COMP_CWORD - 1]}
    tool=${COMP_WORDS[0]}
    COMPREPLY=()

    if ((COMP_CWORD == 1)); then
        words="$(_c3dtool_commands "$tool") help --help --version"
        mapfile -t COMPREPLY < <(compgen -W "$words" -- "$cur")
        return 0
    fi
    command=${COMP_WORDS[1]}
    if [[ $command == help ]]; then
        ((COMP_CWORD == 2)) &&
            mapfile -t COMPREPLY < <(compgen -W "$(_c3dtool_commands "$tool")" -- "$cur")
        return 0
    fi
    # an option's value
    if words=$(_c3dtool_values "$prev"); then
        mapfile -t COMPREPLY < <(compgen -W "$words" -- "$cur")
        return 0
    fi
    if _c3dtool_takes_plain_value "$prev"; then
        return 0
    fi
    if [[ $cur == -* ]]; then
        # --opt=value: the value part
        if [[ $cur == --*=* ]] && words=$(_c3dtool_values "${cur%%=*}"); then
            mapfile -t COMPREPLY < <(compgen -P "${cur%%=*}=" -W "$words" -- "${cur#*=}")
            return 0
        fi
        mapfile -t COMPREPLY < <(compgen -W "$(_c3dtool_options "$tool" "$command")" -- "$cur")
        return 0
    fi
    # file names (directories too, to walk into them)
    mapfile -t COMPREPLY < <(compgen -f -- "$cur")
    for i in "${!COMPREPLY[@]}"; do
        [[ -d ${COMPREPLY[i]} ]] && COMPREPLY[i]+=/
    done
    compopt -o nospace 2>/dev/null
    for i in "${!COMPREPLY[@]}"; do
        [[ ${COMPREPLY[i]} == */ ]] || { compopt +o nospace 2>/dev/null; break; }
    done
    return 0
}

complete -F _c3dtool c3dtool
