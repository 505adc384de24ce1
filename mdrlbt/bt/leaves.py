"""Built-in leaves: AlwaysSuccess, AlwaysFailure, SetBlackboard, UnsetBlackboard, Script,
ScriptCondition (BT.CPP ``actions/always_*.h``, ``set_blackboard_node.h``,
``unset_blackboard_node.h``, ``script_node.h``, ``script_condition.h``)."""

from __future__ import annotations

from mdrlbt.bt.node import ActionNode, ConditionNode
from mdrlbt.bt.script_ports import bind_script
from mdrlbt.bt.status import FAILURE, SUCCESS, Status


class AlwaysSuccess(ActionNode):
    __slots__ = ()

    def execute_tick(self) -> Status:
        self.status = SUCCESS
        return SUCCESS

    def tick(self) -> Status:
        return SUCCESS


class AlwaysFailure(ActionNode):
    __slots__ = ()

    def execute_tick(self) -> Status:
        self.status = FAILURE
        return FAILURE

    def tick(self) -> Status:
        return FAILURE


class SetBlackboard(ActionNode):
    """Writes ``value`` into the entry ``output_key``. A ``value`` of ``{other}`` copies that
    entry's value (of any type); plain text is stored as a string."""

    __slots__ = ("_value", "_output")

    def setup(self) -> None:
        self._value = self.ports["value"]
        self._output = self.output("output_key")

    def tick(self) -> Status:
        self._output.set(self._value.get())
        return SUCCESS


class ScriptNode(ActionNode):
    """Runs the script in ``code`` and returns SUCCESS."""

    __slots__ = ("_code",)

    def setup(self) -> None:
        self._code = bind_script(self, "code")

    def tick(self) -> Status:
        self._code()
        return SUCCESS


class ScriptConditionNode(ConditionNode):
    """SUCCESS if the script in ``code`` evaluates to true, else FAILURE."""

    __slots__ = ("_code",)

    def setup(self) -> None:
        self._code = bind_script(self, "code")

    def tick(self) -> Status:
        return SUCCESS if self._code.holds() else FAILURE


class UnsetBlackboard(ActionNode):
    """Removes the value of the entry named by ``key`` and returns SUCCESS."""

    __slots__ = ("_key",)

    def setup(self) -> None:
        self._key = self.ports["key"]

    def tick(self) -> Status:
        self.blackboard.unset(str(self._key.get()))
        return SUCCESS
